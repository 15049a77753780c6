# The kriging service: sessions' maps from their readings, shared between instances.
bionic_service(kriging kriging_sessions.cpp session_maps.cpp session_worker.cpp ownership.cpp
  kriging_service.cpp kriging_node.cpp)
target_link_libraries(bionic_kriging PUBLIC bionic_session bionic::dds bionic::geostat)
