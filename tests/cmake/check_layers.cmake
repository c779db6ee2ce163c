# CTest driver (cmake -P) of the layering rule (docs/architecture.md): a file of layer L includes
# only headers of L and of the layers below it. The build enforces this for every translation
# unit (each layer's compiler sees only its own and the lower layers' include directories); this
# test also covers headers no translation unit of their own layer includes, and names the
# offending line. Input: -DACSROUTE_SOURCE_DIR=...
set(layers math models guidance analysis simulation pipeline io report batch)
set(problems "")
set(checked 0)
foreach(dir include/acsroute src)
  foreach(layer IN LISTS layers)
    list(FIND layers ${layer} rank)
    file(GLOB files "${ACSROUTE_SOURCE_DIR}/${dir}/${layer}/*.hpp"
                    "${ACSROUTE_SOURCE_DIR}/${dir}/${layer}/*.cpp")
    foreach(file IN LISTS files)
      math(EXPR checked "${checked} + 1")
      file(STRINGS "${file}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]acsroute/")
      foreach(line IN LISTS includes)
        if(NOT line MATCHES "acsroute/([a-z_]+)/")
          string(APPEND problems "\n  ${file}: '${line}' is not in a layer folder")
          continue()
        endif()
        set(target_layer ${CMAKE_MATCH_1})
        list(FIND layers ${target_layer} target_rank)
        if(target_rank EQUAL -1)
          string(APPEND problems "\n  ${file}: '${line}' names an unknown layer")
        elseif(target_rank GREATER rank)
          string(APPEND problems
                 "\n  ${file} (layer ${layer}) includes the higher layer ${target_layer}: ${line}")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()
# Every header and source sits in a layer folder.
file(GLOB stray "${ACSROUTE_SOURCE_DIR}/include/acsroute/*.hpp" "${ACSROUTE_SOURCE_DIR}/src/*.cpp"
     "${ACSROUTE_SOURCE_DIR}/src/*.hpp")
foreach(file IN LISTS stray)
  string(APPEND problems "\n  ${file} is outside the layer folders")
endforeach()
if(checked LESS 40)
  string(APPEND problems "\n  only ${checked} files found: is ACSROUTE_SOURCE_DIR right?")
endif()
if(problems)
  message(FATAL_ERROR "layering violations:${problems}")
endif()
message(STATUS "layering: ${checked} files include only their own and lower layers")
