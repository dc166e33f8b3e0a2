# tissueq::rt: the lock-free primitives (also run under ThreadSanitizer by
# `make tsan`), the latency histogram, Status and the clocks.
tissueq_test(test_rt_primitives
  SOURCES test_latency_histogram.cpp test_mailbox.cpp test_log_ring.cpp test_cycle_trace.cpp
  DEPS tissueq::rt Threads::Threads)
tissueq_test(test_rt_status SOURCES test_status.cpp test_clock.cpp DEPS tissueq::rt)
