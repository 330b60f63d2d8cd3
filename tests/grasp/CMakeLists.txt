# grasp_tests: every tests/grasp/*_test.cpp. nlohmann_json parses the quality command's output.
fingerforge_test_module(grasp FIRST "LpCrossCheck.InHouseAgreesWithClpOnTenThousandSeededSets:FourContacts.InHouseAgreesWithClpOnTenThousandSeededSets" fingerforge_grasp nlohmann_json::nlohmann_json)
