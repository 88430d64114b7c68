# Unit, property, golden-image and parity tests (GoogleTest under CTest).
include(GoogleTest)
# turf_test(name [extra sources...] [ENV VAR=value...])
function(turf_test name)
  cmake_parse_arguments(T "" "" "ENV" ${ARGN})
  add_executable(${name} ${name}.cpp ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PRIVATE turf_test_support GTest::gtest_main)
  if(T_ENV)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "${T_ENV}")
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_library(turf_test_support INTERFACE)
target_link_libraries(turf_test_support INTERFACE turf_bake turf_btf Eigen3::Eigen TBB::tbb)
target_compile_definitions(turf_test_support INTERFACE
  TURF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TURF_BINARY_DIR="${CMAKE_BINARY_DIR}" TURF_BINARY="$<TARGET_FILE:turf>")

turf_test(direction_weights_test)
turf_test(pca_test)
turf_test(asset_test)
turf_test(bake_config_test)
turf_test(raster_test)
target_link_libraries(raster_test PRIVATE turf_raster)
turf_test(render_test)
target_link_libraries(render_test PRIVATE turf_raster)
turf_test(supersampling_test)
target_link_libraries(supersampling_test PRIVATE turf_raster turf_truth)
turf_test(parallax_test)
target_link_libraries(parallax_test PRIVATE turf_raster turf_truth)
turf_test(pyramid_test)
target_link_libraries(pyramid_test PRIVATE turf_raster turf_truth)
if(TURF_BUILD_GL)
  # Mesa's JIT-compiled shaders allocate from code LeakSanitizer cannot name
  # (no module to suppress): leak checking is off for the GL tests only;
  # every other AddressSanitizer check stays on.
  turf_test(gl_test ENV "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1")
  target_link_libraries(gl_test PRIVATE turf_lab)
  add_dependencies(gl_test turf)
endif()
turf_test(scene_test)
target_link_libraries(scene_test PRIVATE turf_scene)
turf_test(truth_test)
target_link_libraries(truth_test PRIVATE turf_truth)
turf_test(tiling_test)
target_link_libraries(tiling_test PRIVATE turf_raster turf_truth)
turf_test(shard_test)
target_link_libraries(shard_test PRIVATE turf_truth)
turf_test(image_metrics_test)
turf_test(interrupt_test)
add_dependencies(interrupt_test turf)
turf_test(cli_test)
add_dependencies(cli_test turf)
target_link_libraries(cli_test PRIVATE turf_raster)
turf_test(stability_test)
target_link_libraries(stability_test PRIVATE turf_raster)
# The explain page in headless Chromium.
add_test(NAME Explain.PageLoadsInABrowser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/explain_test.sh $<TARGET_FILE:turf> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/occluders.json)
set_tests_properties(Explain.PageLoadsInABrowser PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The cluster scripts through a real one-node Slurm (skipped, 77, when Debian's
# slurm-wlm is not installed; scripts/test installs it and requires it).
add_test(NAME Cluster.SlurmArrayAndMergeAreByteIdentical
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:turf> ${PROJECT_SOURCE_DIR})
set_tests_properties(Cluster.SlurmArrayAndMergeAreByteIdentical PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
add_test(NAME Budget.QuickTermsAddUpToTheTotal COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/budget_test.sh $<TARGET_FILE:turf>)
set_tests_properties(Budget.QuickTermsAddUpToTheTotal PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
add_test(NAME Study.QuickCsvAndFallingError COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_test.sh $<TARGET_FILE:turf>)
set_tests_properties(Study.QuickCsvAndFallingError PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# softpipe, the second GL implementation (tests/softpipe_test.sh): needs the X
# display scripts/test starts for it (77 = skipped without one).
add_test(NAME Softpipe.ReplayBitIdenticalOnEveryScene
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/softpipe_test.sh $<TARGET_FILE:turf> ${PROJECT_SOURCE_DIR})
set_tests_properties(Softpipe.ReplayBitIdenticalOnEveryScene PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The longest tests first (COST; CTest orders by it on a machine that has no
# timings yet, as CI's), so that -j2 does not end on one of them alone.
set_tests_properties(Softpipe.ReplayBitIdenticalOnEveryScene PROPERTIES COST 2000)
set_tests_properties(Study.QuickCsvAndFallingError PROPERTIES COST 900)
set_tests_properties(Budget.QuickTermsAddUpToTheTotal PROPERTIES COST 300)
# Library use: install turf, build a consumer with find_package(turf) and
# render a golden to the bit (not under the sanitizers: the consumer is an
# ordinary build).
add_test(NAME Install.ConsumerRendersAGoldenToTheBit
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.ConsumerRendersAGoldenToTheBit PROPERTIES TIMEOUT 300)

# Labels and legends (tests/labels_test.sh): the effects line, parity's
# heat-map legends, bench's table (the study's Figure 5 captions and plot
# scripts are checked by Study.QuickCsvAndFallingError on its own output);
# 77 = skipped.
set(_labels ${CMAKE_CURRENT_SOURCE_DIR}/labels_test.sh $<TARGET_FILE:turf> ${PROJECT_SOURCE_DIR})
add_test(NAME Labels.EffectsLineSaysWhereEachDecisionCameFrom COMMAND ${_labels} effects)
add_test(NAME Labels.ParityHeatmapsHaveALegend COMMAND ${_labels} parity)
add_test(NAME Labels.BenchTableColumnsLineUp COMMAND ${_labels} bench)
set_tests_properties(Labels.EffectsLineSaysWhereEachDecisionCameFrom Labels.ParityHeatmapsHaveALegend
                     Labels.BenchTableColumnsLineUp
                     PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
set_tests_properties(Labels.BenchTableColumnsLineUp PROPERTIES COST 800)
# The portable replay kit and scripts/gpu-parity (tests/kit_test.sh); 77 = skipped.
set(_kit ${CMAKE_CURRENT_SOURCE_DIR}/kit_test.sh $<TARGET_FILE:turf> ${PROJECT_SOURCE_DIR})
add_test(NAME Kit.ReplaysBitIdenticalFromAnEmptyFolder COMMAND ${_kit} kit)
add_test(NAME Kit.GpuParityBundleOfEveryParityScene COMMAND ${_kit} bundle)
set_tests_properties(Kit.ReplaysBitIdenticalFromAnEmptyFolder Kit.GpuParityBundleOfEveryParityScene
                     PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;TURF_SANITIZED=${TURF_SANITIZE}")
# The bundle takes a minute and a half: started first, it overlaps the rest.
set_tests_properties(Kit.GpuParityBundleOfEveryParityScene PROPERTIES COST 1000)
# The layering of docs/design.md §7, checked on every #include.
add_test(NAME Layering.IncludesFollowTheGraph COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
# The docs checked like the include graph (tests/docs_test.sh).
add_test(NAME Docs.EveryFileIsNamedInItsFolderReadme COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR} readmes)
add_test(NAME Docs.EveryCitedSectionExists COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR} sections)
add_test(NAME Docs.EveryCitedFileIsInTheRepository COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR} files)
turf_test(silhouette_test)
target_link_libraries(silhouette_test PRIVATE turf_raster turf_truth)
turf_test(auto_test)
target_link_libraries(auto_test PRIVATE turf_raster)
turf_test(shadow_test)
target_link_libraries(shadow_test PRIVATE turf_raster turf_truth)
turf_test(wide_test)
target_link_libraries(wide_test PRIVATE turf_raster)
# The AVX2 and AVX-512 objects hold nothing that runs or links outside their width.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT TURF_SANITIZE)
  add_test(NAME Wide.AvxObjectRunsNothingBeforeTheChoice
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wide_isa_test.sh $<TARGET_OBJECTS:turf_wide_grass16> 16)
  add_test(NAME Wide.Avx2ObjectRunsNothingBeforeTheChoice
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wide_isa_test.sh $<TARGET_OBJECTS:turf_wide_grass8> 8)
endif()
turf_test(precision_test)
target_link_libraries(precision_test PRIVATE turf_raster)
# Under the sanitizers (about ten times slower) a quarter of the fragments.
if(TURF_SANITIZE)
  target_compile_definitions(precision_test PRIVATE TURF_PRECISION_STRIDE=32)
  target_compile_definitions(interrupt_test PRIVATE TURF_SANITIZED_BUILD=1)
  # The Release suite's sizes and frames; here what runs is for memory and UB.
  target_compile_definitions(silhouette_test PRIVATE TURF_SANITIZED_BUILD=1)
  if(TARGET gl_test)  # not in a build without GL (the ThreadSanitizer one)
    target_compile_definitions(gl_test PRIVATE TURF_SANITIZED_BUILD=1)
  endif()
endif()
