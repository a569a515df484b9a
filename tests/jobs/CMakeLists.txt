# server/jobs: the job engine's units, in process.
gnbench_test(job_spec_test SOURCES job_spec_test.cc LIBS gnbench_jobs)
