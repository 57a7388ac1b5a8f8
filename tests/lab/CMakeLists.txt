# deploy/netlab.sh clock's arithmetic (deploy/tools/lab_clock): the offset due at a time, and
# libfaketime's spelling of it.
fdi_add_test(lab_clock_test LIBS fdi_lab_clock)
