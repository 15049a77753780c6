# The recorder service: every topic into the store, and the store back out after a restart.
bionic_service(recorder recorder.cpp recorder_node.cpp replay.cpp)
target_link_libraries(bionic_recorder PUBLIC bionic_store bionic::dds)
