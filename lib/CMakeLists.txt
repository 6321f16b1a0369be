# The core (decode, validate, encode, clips, sample) needs the standard library and GLM alone.
add_library(md2core STATIC
  src/clips.cpp
  src/decode.cpp
  src/diagnostics.cpp
  src/encode.cpp
  src/engines.cpp
  src/normals.cpp
  src/pcx.cpp
  src/sample.cpp
)
target_include_directories(md2core PUBLIC include PRIVATE src)
target_link_libraries(md2core PUBLIC glm::glm)
