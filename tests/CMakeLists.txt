# The GoogleTest suite. Each test file is its own executable, so that ctest runs them
# in parallel and a failure names the file.

# The instrumented builds (sanitizers, coverage) run shorter fuzz and sweep cases.
set(short_tests OFF)
if(POLYHIT_SANITIZE OR POLYHIT_COVERAGE)
  set(short_tests ON)
endif()

function(polyhit_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE polyhit::kernels GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

polyhit_test(triangle_cases_test)
polyhit_test(polygon_cases_test)
polyhit_test(exact_test)
polyhit_test(exact_polygon_test)
# the exact frame's 256-bit integers, an internal header of kernels/, against GMP
polyhit_test(wide_int_test)
target_include_directories(wide_int_test PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)
target_link_libraries(wide_int_test PRIVATE gmpxx gmp)
# ... and the correct rounding of their quotients to float
polyhit_test(round_to_float_test)
target_include_directories(round_to_float_test PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)
target_link_libraries(round_to_float_test PRIVATE gmpxx gmp)
# the exact refinement's SIMD rounding certificate, compiled once per SIMD ISA as the
# kernels are (cmake/Isas.cmake), each case skipped on a CPU without its ISA
include(${PROJECT_SOURCE_DIR}/cmake/Isas.cmake)
string(REPLACE ";" "|" kernel_isas "${POLYHIT_KERNEL_ISAS}")  # the ISAs compiled in, for the tests below
set(rounding_sources)
foreach(isa sse4_2 avx2 avx512)
  set(ISA ${isa})
  set(ARCH "${POLYHIT_ARCH_${isa}}")
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/rounding_certificate_${isa}.cpp)
  configure_file(support/rounding_certificate.cpp.in ${out} @ONLY)
  set_source_files_properties(${out} PROPERTIES COMPILE_OPTIONS "${POLYHIT_FLAGS_${isa}}")
  list(APPEND rounding_sources ${out})
endforeach()
add_executable(rounding_certificate_test rounding_certificate_test.cpp ${rounding_sources})
target_include_directories(rounding_certificate_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rounding_certificate_test PRIVATE polyhit::kernel_bodies GTest::gtest GTest::gtest_main)
foreach(isa Sse42 Avx2 Avx512)
  add_test(NAME rounding_certificate_${isa} COMMAND rounding_certificate_test --gtest_filter=*.${isa}*)
  set_tests_properties(rounding_certificate_${isa} PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
polyhit_test(ray_structs_test)
target_link_libraries(ray_structs_test PRIVATE polyhit_scenes)
# the identity test runs once per ISA, so that ctest spreads it over the cores
add_executable(isa_identity_test isa_identity_test.cpp)
target_include_directories(isa_identity_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isa_identity_test PRIVATE polyhit::kernels polyhit_scenes GTest::gtest GTest::gtest_main)
foreach(isa scalar sse4_2 avx2 avx512)
  add_test(NAME isa_identity_${isa} COMMAND isa_identity_test --gtest_filter=*/${isa})
  # on a CPU without this ISA every case is a GTEST_SKIP: ctest says skipped, not passed
  set_tests_properties(isa_identity_${isa} PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
polyhit_test(triangulate_test)
polyhit_test(leaf_call_test)
target_link_libraries(leaf_call_test PRIVATE polyhit_scenes)
polyhit_test(models_test)
target_link_libraries(models_test PRIVATE polyhit_scenes)
polyhit_test(agreement_test)
target_link_libraries(agreement_test PRIVATE polyhit_scenes)
polyhit_test(watertight_test)
target_link_libraries(watertight_test PRIVATE polyhit_scenes)
polyhit_test(fill_rule_test)
polyhit_test(embree_adapter_test)
target_link_libraries(embree_adapter_test PRIVATE polyhit_embree)
polyhit_test(soup_errors_test)
target_compile_definitions(soup_errors_test PRIVATE "POLYHIT_TEST_KERNEL_ISAS=\"${kernel_isas}\"")
polyhit_test(weights_test)
polyhit_test(threads_test)
polyhit_test(oracle_margin_test)
polyhit_test(oracle_fill_rules_test)
polyhit_test(atan2_test)
target_link_libraries(atan2_test PRIVATE xsimd)
target_compile_options(atan2_test PRIVATE -ffp-contract=off)
polyhit_test(slab_test)
target_link_libraries(slab_test PRIVATE xsimd)
target_compile_options(slab_test PRIVATE -ffp-contract=off)
target_link_libraries(oracle_margin_test PRIVATE polyhit_exact)
target_link_libraries(oracle_fill_rules_test PRIVATE polyhit_exact)
target_link_libraries(threads_test PRIVATE polyhit_scenes)
foreach(t all_hits_test inside_test)
  polyhit_test(${t})
  target_link_libraries(${t} PRIVATE polyhit_exact polyhit_io)
  target_compile_definitions(${t} PRIVATE POLYHIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()

# The CLI: golden files and every error case. The goldens were worked by hand: the rays
# meet the triangles (0,0,0),(1,0,0),(0,1,0) and the one below it at t = 1 exactly, with
# u = x and v = y (0.25 = 0x1p-2, 0.5 = 0x1p-1); ray 2 stops at tfar 0.5; ray 3 misses.
# In quads.obj ray 0 lies on the square's diagonal, which halfspace gives to fan triangle
# 1 (u = 1/4, v = 0); ray 1 meets the square from below at t = 2 in fan triangle 1
# (u = v = 1/4); ray 4 is in the pentagon's fan triangle 1, (2,0),(3.5,0.5),(2.5,1.2), at
# u = 0.35/1.55 and v = 0.5/1.55.
set(cli_dir ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${cli_out})
function(polyhit_cli_case name)
  cmake_parse_arguments(C "" "GOLDEN;EXPECT_ERROR;COMMAND" "ARGS" ${ARGN})
  if(NOT C_COMMAND)
    set(C_COMMAND trace)
  endif()
  set(out ${cli_out}/${name}.csv)
  # the arguments travel as one |-separated string: a ;-list would be split by add_test
  list(JOIN C_ARGS "|" joined)
  set(defs -DCLI=$<TARGET_FILE:polyhit> "-DARGS=${C_COMMAND}|${joined}|--out|${out}" -DOUT=${out})
  if(C_GOLDEN)
    list(APPEND defs -DGOLDEN=${cli_dir}/${C_GOLDEN})
  else()
    list(APPEND defs "-DEXPECT_ERROR=${C_EXPECT_ERROR}")
  endif()
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} -E rm -f ${out})
  add_test(NAME cli_${name}_run COMMAND ${CMAKE_COMMAND} ${defs} -P ${cli_dir}/run_case.cmake)
  set_tests_properties(cli_${name}_run PROPERTIES DEPENDS cli_${name})
endfunction()
set(scene --scene ${cli_dir}/scene.obj --rays ${cli_dir}/rays.csv)
foreach(isa scalar best)
  polyhit_cli_case(watertight_${isa} ARGS ${scene} --test watertight --isa ${isa} GOLDEN trace_watertight.csv)
endforeach()
foreach(test barycentric halfspace moller_trumbore)
  polyhit_cli_case(${test} ARGS ${scene} --test ${test} GOLDEN trace_watertight.csv)
endforeach()
polyhit_cli_case(any ARGS ${scene} --test moller_trumbore --query any GOLDEN trace_any.csv)
foreach(model soup blocks embree)
  polyhit_cli_case(watertight_model_${model} ARGS ${scene} --test watertight --model ${model} GOLDEN trace_watertight.csv)
  polyhit_cli_case(any_model_${model} ARGS ${scene} --test moller_trumbore --query any --model ${model} GOLDEN trace_any.csv)
endforeach()
polyhit_cli_case(unknown_model ARGS ${scene} --test watertight --model bvh EXPECT_ERROR "--model: bvh not in")
polyhit_cli_case(culled ARGS ${scene} --test watertight --cull GOLDEN trace_culled.csv)
polyhit_cli_case(quads_halfspace ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test halfspace
                 GOLDEN trace_quads_halfspace.csv)
# exact on quads.obj: ray 0, on the diagonal, goes by the tie rule (the line moved to +x)
# to fan triangle 0, (0,0),(1,0),(1,1), at u = 0 and v = 1/4; the rest as halfspace
foreach(fill nonzero even_odd)
  polyhit_cli_case(quads_exact_${fill} ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test exact
                   --fill ${fill} GOLDEN trace_quads_exact.csv)
endforeach()
polyhit_cli_case(unknown_fill ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test exact --fill odd
                 EXPECT_ERROR "--fill: odd not in")
polyhit_cli_case(winding_even_odd ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test winding
                 --fill even_odd EXPECT_ERROR "the winding test counts the nonzero rule only")
polyhit_cli_case(unknown_test ARGS ${scene} --test bogus EXPECT_ERROR "unknown test 'bogus'")
polyhit_cli_case(missing_scene ARGS --scene ${cli_dir}/nope.obj --rays ${cli_dir}/rays.csv --test watertight
                 EXPECT_ERROR "nope.obj: cannot open the file")
polyhit_cli_case(missing_rays ARGS --scene ${cli_dir}/scene.obj --rays ${cli_dir}/nope.csv --test watertight
                 EXPECT_ERROR "nope.csv: cannot open the file")
polyhit_cli_case(index_out_of_range ARGS --scene ${cli_dir}/bad_index.obj --rays ${cli_dir}/rays.csv --test watertight
                 EXPECT_ERROR "bad_index.obj:5: vertex index 7 is out of range")
polyhit_cli_case(short_face ARGS --scene ${cli_dir}/short_face.obj --rays ${cli_dir}/rays.csv --test winding
                 EXPECT_ERROR "short_face.obj:3: a face needs at least 3 vertices")
polyhit_cli_case(malformed_vertex ARGS --scene ${cli_dir}/bad_number.obj --rays ${cli_dir}/rays.csv --test winding
                 EXPECT_ERROR "bad_number.obj:1: 'zero' is not a number")
polyhit_cli_case(wrong_columns ARGS --scene ${cli_dir}/scene.obj --rays ${cli_dir}/short_row.csv --test watertight
                 EXPECT_ERROR "short_row.csv:2: expected 8 columns, found 7")
polyhit_cli_case(bad_header ARGS --scene ${cli_dir}/scene.obj --rays ${cli_dir}/bad_header.csv --test watertight
                 EXPECT_ERROR "bad_header.csv:1: the header must be")
polyhit_cli_case(bad_value ARGS --scene ${cli_dir}/scene.obj --rays ${cli_dir}/bad_value.csv --test watertight
                 EXPECT_ERROR "bad_value.csv:2: column 8: 'abc' is not a number")
# triangle tests triangulate polygon faces (fans here); prim stays the face. Ray 0 lies on
# the square's diagonal, which watertight gives to fan triangle 0 (u = 0, v = 1/4); ray 1
# meets fan triangle 1 from below (u = v = 1/4); ray 4 the pentagon's fan triangle 1.
foreach(test watertight)
  polyhit_cli_case(triangle_test_on_quads_${test} ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test ${test}
                   GOLDEN trace_quads_watertight.csv)
endforeach()
# split: the bent square becomes (v0,v1,v2) with z = 0.05 y and (v0,v2,v3) with z = 0.05 x;
# ray 0 meets the first at z = 0.0125 (t = 0.9875), ray 1 the second from below (t = 2.0125)
polyhit_cli_case(nonplanar_split ARGS --scene ${cli_dir}/bent.obj --rays ${cli_dir}/rays.csv --test winding
                 --nonplanar split GOLDEN trace_bent_split.csv)
polyhit_cli_case(nonplanar_refused ARGS --scene ${cli_dir}/bent.obj --rays ${cli_dir}/rays.csv --test winding
                 EXPECT_ERROR "bent.obj:6: face 0: not planar: vertex")
polyhit_cli_case(triangle_test_on_bowtie ARGS --scene ${cli_dir}/bowtie.obj --rays ${cli_dir}/rays.csv --test watertight
                 EXPECT_ERROR "bowtie.obj:6: face 0: its edges cross")
polyhit_cli_case(unknown_isa ARGS ${scene} --test watertight --isa avx1024 EXPECT_ERROR "unknown ISA 'avx1024'")
# --query all: ray 0 meets both triangles from above (front faces, t = 1 and 2), ray 1
# both from below (back faces), at u = 1/4, v = 1/2; rays 2-4 miss and get one prim -1 row.
foreach(model soup blocks embree)
  polyhit_cli_case(all_hits_${model} ARGS ${scene} --test watertight --query all --model ${model}
                   GOLDEN trace_all_watertight.csv)
endforeach()
polyhit_cli_case(all_hits_quads ARGS --scene ${cli_dir}/quads.obj --rays ${cli_dir}/rays.csv --test watertight
                 --query all GOLDEN trace_all_quads_watertight.csv)

# polyhit inside: nested_cubes.obj is [-2,2]^3 around [-1,1]^3. The points: the centre
# (winding 2), between the shells (1), outside (0), on the inner face x = 1 (flagged; the
# ray along (1, 0.618, 0.382) then leaves through the outer shell only: 1), and on the
# inner face z = -1 (flagged; the ray goes in, so it leaves both: 2).
set(inside_args --scene ${cli_dir}/nested_cubes.obj --points ${cli_dir}/points.csv)
foreach(test watertight exact winding)
  foreach(model soup embree)
    polyhit_cli_case(inside_${test}_${model} COMMAND inside ARGS ${inside_args} --test ${test} --model ${model}
                     GOLDEN inside_nested.csv)
  endforeach()
endforeach()
polyhit_cli_case(inside_even_odd COMMAND inside ARGS ${inside_args} --fill even-odd GOLDEN inside_nested_even_odd.csv)
polyhit_cli_case(inside_open_mesh COMMAND inside ARGS --scene ${cli_dir}/quads.obj --points ${cli_dir}/points.csv
                 EXPECT_ERROR "quads.obj:[0-9]+: the mesh is not closed: edge .* is a boundary edge")
polyhit_cli_case(inside_bad_point COMMAND inside ARGS --scene ${cli_dir}/nested_cubes.obj --points ${cli_dir}/bad_point.csv
                 EXPECT_ERROR "bad_point.csv:3: point 1: a coordinate is not finite")
polyhit_cli_case(inside_bad_header COMMAND inside ARGS --scene ${cli_dir}/nested_cubes.obj --points ${cli_dir}/rays.csv
                 EXPECT_ERROR "rays.csv:1: the header must be 'x,y,z'")

# find_package(polyhit) from an outside project, against a fresh install.
set(consumer_flags "")
if(POLYHIT_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
elseif(POLYHIT_COVERAGE)
  set(consumer_flags "--coverage")
elseif(POLYHIT_TSAN)
  set(consumer_flags "-fsanitize=thread")
endif()
add_test(NAME find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work "-DEXTRA_FLAGS=${consumer_flags}"
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

# No ISA's translation unit exports a merge-able symbol that another ISA could take over.
add_test(NAME isa_symbols_are_private
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:polyhit_kernels>,|>"
                 "-DISAS=${kernel_isas}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/isa_symbols.cmake)

# A short fuzz against Embree (the sanitizer and coverage builds run a tenth of it).
if(short_tests)
  set(fuzz_rays_triangles 5000)
  set(fuzz_rays_polygons 2000)
else()
  set(fuzz_rays_triangles 50000)
  set(fuzz_rays_polygons 20000)
endif()
foreach(prims triangles polygons)
  add_test(NAME fuzz_${prims}
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:polyhit> -DPRIMS=${prims} -DRAYS=${fuzz_rays_${prims}}
                   -DJSON=${CMAKE_CURRENT_BINARY_DIR}/fuzz_${prims}.json -DREPRO=${CMAKE_CURRENT_BINARY_DIR}/fuzz_${prims}.repro
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_check.cmake)
endforeach()

# Short sweeps: the stability guarantees (every sweep also checks no NaN and ISA identity).
if(short_tests)
  set(sweep_rays 60)
else()
  set(sweep_rays 400)
endif()
foreach(sweep edge-distance shared-edges grazing magnitude sliver poly-shared-edges poly-vertex-on-ray poly-concave
              poly-self-intersecting poly-nonplanar poly-size winding-angle-error)
  add_test(NAME sweep_${sweep}
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:polyhit> -DSWEEP=${sweep} -DRAYS=${sweep_rays}
                   -DJSON=${CMAKE_CURRENT_BINARY_DIR}/sweep_${sweep}.json -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_check.cmake)
endforeach()

# The libFuzzer target (clang only): cmake -DPOLYHIT_LIBFUZZER=ON with CXX=clang++.
if(POLYHIT_LIBFUZZER)
  add_executable(polyhit_libfuzzer libfuzzer/fuzz_target.cpp)
  target_link_libraries(polyhit_libfuzzer PRIVATE polyhit_io)
  target_link_options(polyhit_libfuzzer PRIVATE -fsanitize=fuzzer)
else()
  # the same target over the kept corpus, in the ordinary build
  add_executable(libfuzzer_corpus_replay libfuzzer/fuzz_target.cpp libfuzzer/replay_corpus.cpp)
  target_link_libraries(libfuzzer_corpus_replay PRIVATE polyhit_io)
  add_test(NAME libfuzzer_corpus_replay COMMAND libfuzzer_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer/corpus)
  set_tests_properties(libfuzzer_corpus_replay PROPERTIES PASS_REGULAR_EXPRESSION "replayed [0-9]+ inputs")
endif()

# The same binaries with the ISA forced through the environment; on a CPU without it they
# skip (support/forced_isa.cpp), and ctest says so.
foreach(t triangle_cases_test polygon_cases_test agreement_test models_test)
  target_sources(${t} PRIVATE support/forced_isa.cpp)
endforeach()
foreach(isa sse4_2 avx2)
  foreach(t triangle_cases_test polygon_cases_test agreement_test)
    add_test(NAME ${t}_POLYHIT_ISA_${isa} COMMAND ${t})
    set_tests_properties(${t}_POLYHIT_ISA_${isa} PROPERTIES ENVIRONMENT "POLYHIT_ISA=${isa}"
                         SKIP_REGULAR_EXPRESSION "so the forced run is skipped")
  endforeach()
  # the blocks model's ray packets: each ISA's bounds on a packet's lanes (simd::lane_minima)
  add_test(NAME models_test_blocks_POLYHIT_ISA_${isa} COMMAND models_test --gtest_filter=Models.Blocks*)
  set_tests_properties(models_test_blocks_POLYHIT_ISA_${isa} PROPERTIES ENVIRONMENT "POLYHIT_ISA=${isa}"
                       SKIP_REGULAR_EXPRESSION "so the forced run is skipped")
endforeach()
# fuzz and sweep JSON go through the same whole-or-nothing writer as the CLI's CSV
add_test(NAME sweep_json_unwritable COMMAND polyhit sweep --sweep grazing --rays 1 --json ${CMAKE_CURRENT_BINARY_DIR}/no/such/dir/sweep.json)
set_tests_properties(sweep_json_unwritable PROPERTIES PASS_REGULAR_EXPRESSION "sweep.json: cannot write the file")
add_test(NAME info_scene_quads COMMAND polyhit info --scene ${CMAKE_CURRENT_SOURCE_DIR}/cli/quads.obj)
set_tests_properties(info_scene_quads PROPERTIES PASS_REGULAR_EXPRESSION
                     "faces: 2 \\(4 vertices: 1, 5 vertices: 1\\).*concave: 0.*closed: no \\(9 boundary edges.*triangles: 5")
add_test(NAME info_scene_spot COMMAND polyhit info --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/spot.obj)
set_tests_properties(info_scene_spot PROPERTIES PASS_REGULAR_EXPRESSION
                     "faces: 5856 \\(3 vertices: 5856\\).*closed: yes \\(0 boundary.*automatic model: embree.*watertight: soup 36 blocks [0-9]+ embree [0-9]+")
add_test(NAME info_shows_POLYHIT_ISA COMMAND polyhit info)
# (scalar: the one ISA every build has, POLYHIT_ISAS)
set_tests_properties(info_shows_POLYHIT_ISA PROPERTIES ENVIRONMENT "POLYHIT_ISA=scalar"
                     PASS_REGULAR_EXPRESSION "compiled ISAs: scalar.*best: scalar \\(POLYHIT_ISA=scalar\\)")
# an unknown POLYHIT_ISA is refused before anything is printed
add_test(NAME info_refuses_unknown_POLYHIT_ISA COMMAND polyhit info)
set_tests_properties(info_refuses_unknown_POLYHIT_ISA PROPERTIES ENVIRONMENT "POLYHIT_ISA=avx1024"
                     PASS_REGULAR_EXPRESSION "^polyhit: POLYHIT_ISA=avx1024: unknown ISA")
# reproducers for the ISA judged, not only for scalar (--isa best once wrote none)
foreach(isa scalar best)
  add_test(NAME fuzz_reproducers_${isa}
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:polyhit> -DISA=${isa}
                   -DJSON=${CMAKE_CURRENT_BINARY_DIR}/fuzz_repro_${isa}.json
                   -DREPRO=${CMAKE_CURRENT_BINARY_DIR}/fuzz_repro_${isa}.repro
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_repro_check.cmake)
endforeach()
add_test(NAME fuzz_obj_scene
         COMMAND polyhit fuzz --scene ${CMAKE_CURRENT_SOURCE_DIR}/cli/scene.obj --rays 3000 --isa best
                 --repro ${CMAKE_CURRENT_BINARY_DIR}/fuzz_obj.repro)
# spot (5,856 triangles) judged in the embree model; soup and blocks must match it bit
# for bit (the fuzz exits 1 on any model_mismatch)
if(short_tests)
  set(fuzz_rays_spot 150)
else()
  set(fuzz_rays_spot 1500)
endif()
add_test(NAME fuzz_spot_embree_model
         COMMAND polyhit fuzz --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/spot.obj --model embree --rays ${fuzz_rays_spot} --isa all
                 --repro ${CMAKE_CURRENT_BINARY_DIR}/fuzz_spot.repro)
# polyhit fuzz --replay: three kept reproducers (two triangle, one polygon) rerun through
# the real driver on every ISA, with the oracle's diagnosis
add_test(NAME fuzz_replay COMMAND polyhit fuzz --replay ${CMAKE_CURRENT_SOURCE_DIR}/cli/three.repro)
set_tests_properties(fuzz_replay PROPERTIES PASS_REGULAR_EXPRESSION
                     "moller_trumbore on scalar, workload hit-heavy: false_miss.*polyhit scalar: miss.*prim 17:.*ours \\(scalar\\): miss.*verdict: inside.*wrong_prim.*polyhit scalar: prim 9.*polygons winding_angle.*polyhit scalar: prim 9.*exact: nonzero miss, even-odd miss.*3 reproducers replayed")
# polyhit demo: the built-in cube, every test; the first two rays hit faces at t = 1 and 2
add_test(NAME demo_traces_the_cube COMMAND polyhit demo)
set_tests_properties(demo_traces_the_cube PROPERTIES PASS_REGULAR_EXPRESSION
                     "a unit cube, 6 rays.*triangles watertight +#0 +t=1.000 f0 +#3 +t=2.000.*quads +exact +#0 +t=1.000 f1 +#1 +t=2.000 f1")

# The README's tables of the runs kept in git (bench/results/) are what those runs give;
# make readme rewrites them (bench/readme_tables.py).
add_test(NAME readme_tables_match_committed_runs
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/readme_tables.py --check --committed
                 ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(readme_tables_match_committed_runs PROPERTIES
                     PASS_REGULAR_EXPRESSION "readme_tables: [1-9][0-9]* table\\(s\\) checked, 0 differ")
