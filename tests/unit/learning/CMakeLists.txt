tissueq_test(test_learning
  SOURCES test_features.cpp test_schedules_rng.cpp test_q_learner.cpp test_toy_plant_learning.cpp
          test_baselines.cpp test_decision_rules.cpp
  DEPS tissueq::learning tissueq_alloc_guard)
tissueq_test(test_policy_file
  SOURCES test_policy_file.cpp
  DEPS tissueq::learning_io)
