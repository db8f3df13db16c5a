# Tests of the io module.
rigcal_add_test(io target_yaml_test SRCS target_yaml_test.cc DEPS rigcal_io)
rigcal_add_test(io camchain_yaml_test SRCS camchain_yaml_test.cc DEPS rigcal_io)
rigcal_add_test(io dataset_test SRCS dataset_test.cc DEPS rigcal_io)
rigcal_add_test(io camchain_models_test SRCS camchain_models_test.cc DEPS rigcal_io)
