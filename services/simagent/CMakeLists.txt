# Simulated agents: a swarm that walks a synthetic field in place of the phones.
bionic_service(simagent sim_swarm.cpp simagent_service.cpp simagent_node.cpp)
target_link_libraries(bionic_simagent PUBLIC bionic_session bionic::dds bionic::fields bionic::search)
