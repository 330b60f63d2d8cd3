fingerforge_test_module(cad fingerforge_cad TBB::tbb)
