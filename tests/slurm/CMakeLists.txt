# Slurm for real (scripts/slurm/local-cluster): sharded gnbench-eval and gnbench-dataset through
# sbatch arrays, and the server's Slurm workers with faults. Runs as root (the daemons do).
gnbench_script_test(slurm_test ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh)
set_tests_properties(slurm_test PROPERTIES RESOURCE_LOCK slurm TIMEOUT 900)
