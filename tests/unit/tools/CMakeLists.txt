hfc_unit_test(hfc_topic_core_test
  SOURCES topic_catalog_test.cpp sample_record_test.cpp rate_meter_test.cpp topic_table_test.cpp
  LIBS hfc_topic_core)
if(HFC_BUILD_DDS)
  hfc_unit_test(hfc_sample_decoder_test SOURCES sample_decoder_test.cpp LIBS hfc_topic_dds)
endif()
hfc_unit_test(hfc_scenario_generator_test SOURCES scenario_generator_test.cpp LIBS hfc_scenario_generator)
