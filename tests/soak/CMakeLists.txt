# deploy/soak.sh's growth verdict (deploy/tools/soak_verdict), on CSVs made in the test.
fdi_add_test(soak_verdict_test LIBS fdi_soak_verdict)
