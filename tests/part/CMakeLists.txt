fingerforge_test_module(part fingerforge_part TBB::tbb)
