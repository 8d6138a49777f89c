hfc_unit_test(hfc_app_test SOURCES realtime_scheduling_test.cpp LIBS hfc_app)
