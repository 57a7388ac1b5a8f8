# deploy/netlab.sh clock's arithmetic (deploy/tools/lab_clock): the offset due at a time, and
# libfaketime's spelling of it.
fdi_add_test(lab_clock_test LIBS fdi_lab_clock)
# The bursty loss of the lab's channel stage (deploy/tools/gilbert_elliott): mean loss and burst
# length over many simulated packets, the seed, the refusals.
fdi_add_test(gilbert_elliott_test LIBS fdi_gilbert_elliott)
# The distance-driven radio channel (deploy/tools/radio_channel): path loss, BER/PER, retries,
# shadowing.
fdi_add_test(radio_channel_test LIBS fdi_radio_channel)
# The distance-driven channel stage (deploy/tools/radio_stage, radio_link) and the position file
# it follows (fdi/io/position_file.hpp).
fdi_add_test(radio_stage_test LIBS fdi_radio_channel)
# The shared medium's airtime (deploy/tools/medium_airtime): the traffic model, the presets, the
# verdict.
fdi_add_test(medium_airtime_test LIBS fdi_medium_airtime)
