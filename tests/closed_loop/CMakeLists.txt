# Closed-loop, reproducibility, n-joint and config-validation tests of the
# control core on the simulated bench (in-process, through the wire codec).
add_executable(closed_loop_tests closed_loop_test.cc reproducibility_test.cc chain_test.cc
                                 config_errors_test.cc)
target_link_libraries(closed_loop_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(closed_loop_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(closed_loop_tests PROPERTIES TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# `mrm-lab params` prints every declared table whole (it once read each
# table's size before fetching the table: no controller rows, a crash after).
add_test(NAME lab.params_lists_every_table
         COMMAND sh -c "out=$($<TARGET_FILE:mrm-lab> params) || exit 1; echo \"$out\" | grep -q '^| `eso_omega0_rad_s`' && echo \"$out\" | grep -q '^| `stiction_v_rad_s`' && test $(echo \"$out\" | grep -c '^| `') -ge 60")
