find_package(GTest REQUIRED)
include(GoogleTest)

# gltf/test_compact.cpp decodes Draco with Draco's own decoder; its headers need the warnings off.
set_source_files_properties(gltf/test_compact.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra;-Wno-sign-conversion;-Wno-old-style-cast;-Wno-useless-cast")
# One folder per part, as the library and the command line are (docs/architecture.md).
add_executable(md2_tests
  support/helpers.cpp
  core/test_decode.cpp core/test_content.cpp core/test_diagnostics.cpp core/test_encode.cpp core/test_clips.cpp core/test_engines.cpp core/test_engine_sweeps.cpp core/test_engine_outputs.cpp core/test_import_obj.cpp core/test_corpus.cpp
  gltf/test_gltf.cpp gltf/test_gltf_meshes.cpp gltf/test_gltf_threads.cpp gltf/test_compact.cpp gltf/test_import_gltf.cpp gltf/test_import_fit.cpp gltf/test_import_atlas.cpp gltf/test_import_merge.cpp gltf/test_import_draco.cpp
  image/test_png.cpp image/test_image_convert.cpp image/test_palette.cpp image/test_imageio.cpp image/test_gif.cpp
  render/test_render.cpp render/test_render_vat.cpp render/test_camera.cpp render/test_vat.cpp render/test_doc_images.cpp
  cli/test_cli.cpp cli/test_cli_codes.cpp cli/test_cli_docs.cpp cli/test_io.cpp cli/test_batch.cpp cli/test_files_from.cpp cli/test_convert.cpp cli/test_bake.cpp cli/test_catalog.cpp cli/test_players.cpp cli/test_player_folders.cpp
)
# stb_image_write: cli/test_player_folders.cpp writes JPEG skins as downloaded folders hold them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TEST_STB REQUIRED IMPORTED_TARGET stb)
target_link_libraries(md2_tests PRIVATE md2core md2cli md2gif PkgConfig::OIIO PkgConfig::TEST_STB GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco)
# OpenImageIO's headers trip the strict warnings; the tests write and read images with it.
set_source_files_properties(image/test_imageio.cpp image/test_gif.cpp render/test_doc_images.cpp render/test_vat.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-deprecated-declarations")
# The library's internal headers some tests reach for name their folder from lib/src.
target_include_directories(md2_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/src)
md2_unity(md2_tests)
# The tests' own code is compiled without optimisation: they call the library as it is built
# (optimised), and optimising some forty test files is most of a build's time (make test builds
# twice: the release build and the sanitizer build).
target_compile_options(md2_tests PRIVATE -O0)
# The headers every test file includes, parsed once (GoogleTest, the library, JSON, the standard
# library's containers): about half of what compiling a test file costs.
target_precompile_headers(md2_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <md2/md2.hpp> <filesystem> <fstream>
  <map> <sstream> <string> <vector>)
target_compile_definitions(md2_tests PRIVATE
  MD2_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MD2_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MD2TOOL_BINARY="$<TARGET_FILE:md2tool>"
  MD2TOOL_MODULE="$<TARGET_FILE:md2tool-oiio>")
gtest_discover_tests(md2_tests DISCOVERY_TIMEOUT 60)

# Real clients over real outputs: make_outputs.sh writes them (a fixture), then the Khronos
# glTF-Validator (every output: 0 errors, 0 warnings), three.js's GLTFLoader and Blender's
# importer (the sample outputs: one morph target per non-base frame, one animation per clip,
# the skin). The npm packages are installed by `make test` into ${CMAKE_BINARY_DIR}/npm.
set(MD2_CLIENT_OUT ${CMAKE_BINARY_DIR}/client-out)
set(MD2_NODE_MODULES ${CMAKE_BINARY_DIR}/npm/node_modules)
set(MD2_CLIENTS ${CMAKE_CURRENT_SOURCE_DIR}/clients)
add_test(NAME clients.make_outputs
  COMMAND bash ${MD2_CLIENTS}/make_outputs.sh $<TARGET_FILE:md2tool> ${MD2_CLIENT_OUT} ${PROJECT_SOURCE_DIR}/../shared/corpus)
set_tests_properties(clients.make_outputs PROPERTIES FIXTURES_SETUP client_outputs)
set(MD2_SAMPLE_SPECS
  ${MD2_CLIENT_OUT}/sample/sample.glb:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample.gltf:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample_step.glb:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample_dense.glb:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample_variants.glb:18:4:2
  ${MD2_CLIENT_OUT}/sample/sample_none.glb:18:1:1
  ${MD2_CLIENT_OUT}/sample/sample_flipbook.glb:54:4:1
  ${MD2_CLIENT_OUT}/sample/sample_flipbook.gltf:54:4:1
  ${MD2_CLIENT_OUT}/sample/sample_quantized.glb:18:4:1)
# EXT_meshopt_compression: three.js decodes it with its MeshoptDecoder; Debian's Blender 3.4
# importer has no meshopt support, so it is not given these.
set(MD2_MESHOPT_SPECS
  ${MD2_CLIENT_OUT}/sample/sample_meshopt.glb:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample_meshopt.gltf:18:4:1
  ${MD2_CLIENT_OUT}/sample/sample_meshopt_posonly.glb:18:4:1)
add_test(NAME clients.validator.sample COMMAND node ${MD2_CLIENTS}/validate.mjs ${MD2_NODE_MODULES} ${MD2_CLIENT_OUT}/sample)
add_test(NAME clients.validator.player COMMAND node ${MD2_CLIENTS}/validate.mjs ${MD2_NODE_MODULES} ${MD2_CLIENT_OUT}/player)
# A player: body and weapon play in step in three.js, and Blender imports both with the variants.
set(MD2_PLAYER_SPECS ${MD2_CLIENT_OUT}/player/robot.glb:3 ${MD2_CLIENT_OUT}/player/robot.gltf:3
  ${MD2_CLIENT_OUT}/player/robot_quantized.glb:3)
add_test(NAME clients.threejs.player COMMAND node ${MD2_CLIENTS}/three_player_check.mjs ${MD2_NODE_MODULES}
  ${MD2_PLAYER_SPECS} ${MD2_CLIENT_OUT}/player/robot_meshopt.glb:3 ${MD2_CLIENT_OUT}/player/robot_flipbook.glb:3)
add_test(NAME clients.blender.player
  COMMAND blender -b --factory-startup --python-exit-code 1 -P ${MD2_CLIENTS}/blender/blender_player_check.py -- ${MD2_PLAYER_SPECS})
# Vertex animation textures: the static meshes validate, three.js and Blender import them (no
# targets, no clips, the skin), and three.js plays their EXR the way docs/vat.md's shader does.
set(MD2_VAT_SPECS ${MD2_CLIENT_OUT}/vat/sample.glb:0:0:1 ${MD2_CLIENT_OUT}/vat/sample_offset.glb:0:0:1
  ${MD2_CLIENT_OUT}/vat/sample_png16.glb:0:0:1)
# md2tool catalog in Debian's chromium (puppeteer-core, file:// URLs): skipped (77) without them.
add_test(NAME clients.chromium.catalog COMMAND node ${MD2_CLIENTS}/catalog_check.mjs ${MD2_NODE_MODULES}
  $<TARGET_FILE:md2tool> ${CMAKE_BINARY_DIR}/catalog-check)
set_tests_properties(clients.chromium.catalog PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME clients.validator.vat COMMAND node ${MD2_CLIENTS}/validate.mjs ${MD2_NODE_MODULES} ${MD2_CLIENT_OUT}/vat)
add_test(NAME clients.threejs.vat COMMAND node ${MD2_CLIENTS}/three_vat_check.mjs ${MD2_NODE_MODULES}
  ${MD2_CLIENT_OUT}/vat/sample ${MD2_CLIENT_OUT}/vat/sample_offset ${MD2_CLIENT_OUT}/vat/robot ${MD2_CLIENT_OUT}/vat/robot_weapon
  ${MD2_CLIENT_OUT}/vat/sample=${MD2_CLIENT_OUT}/vat/sample_offset)
# docs/vat.md's shaders compile and link as GLSL ES 3.00 behind three.js's declarations.
add_test(NAME clients.glsl.vat COMMAND bash ${MD2_CLIENTS}/check_doc_glsl.sh ${PROJECT_SOURCE_DIR}/docs/vat.md)
add_test(NAME clients.validator.corpus COMMAND node ${MD2_CLIENTS}/validate.mjs ${MD2_NODE_MODULES} ${MD2_CLIENT_OUT}/corpus)
add_test(NAME clients.validator.corpus_meshopt COMMAND node ${MD2_CLIENTS}/validate.mjs ${MD2_NODE_MODULES} ${MD2_CLIENT_OUT}/corpus_meshopt)
add_test(NAME clients.threejs COMMAND node ${MD2_CLIENTS}/three_check.mjs ${MD2_NODE_MODULES} ${MD2_SAMPLE_SPECS} ${MD2_MESHOPT_SPECS}
  ${MD2_VAT_SPECS})
# Blender's importer decodes Draco through libextern_draco.so, which Debian's Blender lacks:
# the test builds one on Debian's libdraco (tests/clients/blender/draco) and points Blender at it.
add_library(extern_draco SHARED clients/blender/draco/extern_draco.cpp)
target_link_libraries(extern_draco PRIVATE draco::draco)
set_target_properties(extern_draco PROPERTIES OUTPUT_NAME extern_draco)
target_compile_options(extern_draco PRIVATE -w)
add_test(NAME clients.blender
  COMMAND ${CMAKE_COMMAND} -E env BLENDER_EXTERN_DRACO_LIBRARY_PATH=$<TARGET_FILE:extern_draco>
          blender -b --factory-startup --python-exit-code 1 -P ${MD2_CLIENTS}/blender/blender_check.py --
          ${MD2_SAMPLE_SPECS} ${MD2_CLIENT_OUT}/sample/sample_draco.glb:0:0:1 ${MD2_VAT_SPECS})
set_tests_properties(clients.validator.sample clients.validator.corpus clients.validator.corpus_meshopt clients.threejs
  clients.blender clients.validator.player clients.threejs.player clients.blender.player clients.validator.vat
  clients.threejs.vat PROPERTIES FIXTURES_REQUIRED client_outputs)
# glTF -> MD2 with a real exporter: Blender builds a shape-keyed, armature-bent model and exports
# it; the MD2 loads in all three engines and its frame matches Blender's own evaluated geometry
# (silhouette IoU >= 0.98). Self-contained (no fixture); it runs after make_outputs, which
# empties client-out. Skipped (77) without OpenGL.
add_test(NAME clients.blender.md2
  COMMAND bash ${MD2_CLIENTS}/blender/blender_md2_check.sh $<TARGET_FILE:md2tool> ${CMAKE_BINARY_DIR}/client-out/blender_md2)
set_tests_properties(clients.blender.md2 PROPERTIES SKIP_RETURN_CODE 77 DEPENDS clients.make_outputs)
# Fitting to the engines: Blender's skinned column over every limit, its frames against Blender's.
add_test(NAME clients.blender.fit
  COMMAND bash ${MD2_CLIENTS}/blender/blender_fit_check.sh $<TARGET_FILE:md2tool> ${CMAKE_BINARY_DIR}/client-out/blender_fit)
# One skin from every material: Blender's column in a texture and two flat colours; each
# triangle's skin colour and the drawing's against Blender's materials. Skipped (77) without OpenGL.
add_test(NAME clients.blender.atlas
  COMMAND bash ${MD2_CLIENTS}/blender/blender_atlas_check.sh $<TARGET_FILE:md2tool> ${CMAKE_BINARY_DIR}/client-out/blender_atlas)
set_tests_properties(clients.blender.atlas PROPERTIES SKIP_RETURN_CODE 77 DEPENDS clients.make_outputs)
# Without ../shared/corpus the corpus folders are empty: skip rather than fail.
set_tests_properties(clients.validator.corpus clients.validator.corpus_meshopt PROPERTIES SKIP_REGULAR_EXPRESSION "no glTF files in")

# Without a usable EGL vendor, render-thumbnail says what is missing, exits 3 and writes nothing.
add_test(NAME render.without_gl
  COMMAND sh -c "rm -rf nogl && mkdir nogl && \"$1\" make-sample -q -o nogl && __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json \"$1\" render-thumbnail nogl/sample.md2 -o nogl/t.png 2>nogl/err; code=$?; cat nogl/err; test $code -eq 3 && grep -q 'error\\[GL_UNAVAILABLE\\]' nogl/err && test ! -e nogl/t.png"
    sh $<TARGET_FILE:md2tool>
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# The generated man pages render without a warning, and the completions work in their shells
# (zsh and fish only when installed: skipped otherwise).
add_test(NAME cli_docs.man_groff
  COMMAND sh -c "status=0; for p in \"$1\"/docs/man/*.1; do w=$(groff -ww -z -man \"$p\" 2>&1); if [ -n \"$w\" ]; then echo \"$p: $w\"; status=1; fi; done; exit $status"
    sh ${PROJECT_SOURCE_DIR})
add_test(NAME cli_docs.bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_completions.sh bash ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/completion-check)
add_test(NAME cli_docs.zsh_syntax COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_completions.sh zsh ${PROJECT_SOURCE_DIR})
add_test(NAME cli_docs.fish_syntax COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_completions.sh fish ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_docs.zsh_syntax cli_docs.fish_syntax PROPERTIES SKIP_RETURN_CODE 77)

# What `make install` puts in place, used from outside the build: a DESTDIR install with prefix
# /usr, the installed md2tool (--version, make-sample, convert), and a program built on the
# installed CMake package (md2tool::md2, md2tool::md2_static) and on md2.pc.
add_test(NAME install.tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/install-test)
set_tests_properties(install.tree PROPERTIES TIMEOUT 180)

# docs/batch.md's GNU parallel recipe over the corpus matches one `convert -r` run (skipped
# without ../shared/corpus, GNU parallel or jq).
add_test(NAME batch.parallel_recipe
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch/parallel_recipe.sh $<TARGET_FILE:md2tool> ${PROJECT_SOURCE_DIR}/../shared/corpus
          ${CMAKE_BINARY_DIR}/parallel-recipe)
set_tests_properties(batch.parallel_recipe PROPERTIES SKIP_REGULAR_EXPRESSION "^SKIP:")

# The layout of docs/architecture.md's table: every quoted include of lib/, tools/, tests/,
# bench/ and fuzz/ points down or sideways, every source folder has a row, no folder is over 16
# files (cmake/check_layout.cmake; make format-check runs it too, before anything is built).
# Its own test gives it small trees that break each rule and expects each to fail.
add_test(NAME layout.includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake)
add_test(NAME layout.check_fails_when_it_should
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/layout-check)
