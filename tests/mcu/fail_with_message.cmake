# A CTest case that always fails with MESSAGE: stands in for tests that could
# not be registered, so that their absence is reported instead of silent.
message(FATAL_ERROR "${MESSAGE}")
