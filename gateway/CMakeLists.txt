# The HTTPS gateway between phones and DDS (docs/api.md).
add_library(bionic_gateway STATIC certificate.cpp gateway_store.cpp event_hub.cpp validation.cpp
  json_check.cpp stream_counter.cpp registry.cpp registry_archive.cpp registry_capacity.cpp registry_options.cpp registry_readings.cpp session_rules.cpp api_views.cpp
  reading_admission.cpp rate_limiter.cpp tokens.cpp qr_svg.cpp http_api.cpp connection_guard.cpp connection_stream.cpp
  gateway_node.cpp gateway_service.cpp field_shape.cpp
  routes.cpp session_routes.cpp agent_routes.cpp map_routes.cpp event_routes.cpp progress.cpp secrets.cpp
  display_name.cpp)
# ICU normalises people's names (NFC) and tells names that only look alike (UTS #39).
find_package(ICU REQUIRED COMPONENTS uc i18n)
target_include_directories(bionic_gateway PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bionic_gateway PUBLIC bionic_session bionic_store bionic::dds bionic::search
  bionic::api_proto PkgConfig::HTTPLIB
  OpenSSL::SSL OpenSSL::Crypto PkgConfig::QRENCODE GDAL::GDAL ICU::uc ICU::i18n)
# Where the pages are when running from the source tree; images pass --webapp.
target_compile_definitions(bionic_gateway PRIVATE BIONIC_WEBAPP_DIR="${PROJECT_SOURCE_DIR}/webapp")
