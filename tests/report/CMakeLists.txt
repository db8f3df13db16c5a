rigcal_add_test(report report_test SRCS report_test.cc DEPS rigcal_report nlohmann_json::nlohmann_json ${OpenCV_LIBS})
