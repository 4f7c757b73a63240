# Generates the DDS types (fastddsgen) and the protobuf records (protoc) into the build tree.
set(ARL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${ARL_GEN_DIR})

set(dds_sources
    ${ARL_GEN_DIR}/arl.cxx ${ARL_GEN_DIR}/arlPubSubTypes.cxx ${ARL_GEN_DIR}/arlTypeObject.cxx)
add_custom_command(
  OUTPUT ${dds_sources} ${ARL_GEN_DIR}/arl.h ${ARL_GEN_DIR}/arlPubSubTypes.h
         ${ARL_GEN_DIR}/arlTypeObject.h
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${ARL_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/arl.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arl.idl
  COMMENT "fastddsgen arl.idl"
  VERBATIM)
add_library(arl_idl STATIC ${dds_sources})
target_include_directories(arl_idl SYSTEM PUBLIC ${ARL_GEN_DIR})
target_link_libraries(arl_idl PUBLIC fastrtps fastcdr)
set_target_properties(arl_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Each task's config message lives in its folder (sim/<task>/<task>.proto), imported by arl.proto;
# a new task folder's message is found here without an edit (re-run cmake if it is not).
file(GLOB task_protos CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim/*/*.proto)
set(task_proto_sources)
set(task_proto_headers)
foreach(proto ${task_protos})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  list(APPEND task_proto_sources ${ARL_GEN_DIR}/${stem}.pb.cc)
  list(APPEND task_proto_headers ${ARL_GEN_DIR}/${stem}.pb.h)
endforeach()
list(TRANSFORM task_protos PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE task_proto_paths)
add_custom_command(
  OUTPUT ${ARL_GEN_DIR}/arl.pb.cc ${ARL_GEN_DIR}/arl.pb.h ${task_proto_sources} ${task_proto_headers}
  COMMAND protobuf::protoc --cpp_out=${ARL_GEN_DIR} -I${CMAKE_CURRENT_SOURCE_DIR} -I${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/arl.proto ${task_proto_paths}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arl.proto ${task_proto_paths}
  COMMENT "protoc arl.proto and the tasks' messages"
  VERBATIM)
add_library(arl_proto STATIC ${ARL_GEN_DIR}/arl.pb.cc ${task_proto_sources})
target_include_directories(arl_proto SYSTEM PUBLIC ${ARL_GEN_DIR})
target_link_libraries(arl_proto PUBLIC protobuf::libprotobuf)
set_target_properties(arl_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
