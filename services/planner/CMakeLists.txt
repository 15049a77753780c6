# The planner service: each agent's next goal from the newest map.
bionic_service(planner planner_sessions.cpp planner_lanes.cpp planner_service.cpp planner_node.cpp)
target_link_libraries(bionic_planner PUBLIC bionic_session bionic::dds bionic::geostat bionic::search)
