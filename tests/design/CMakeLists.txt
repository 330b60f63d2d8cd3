# The module's one long test starts first; the CLI's long design runs (DesignRun.*) are in
# tests/cli, which names them itself.
fingerforge_test_module(design FIRST "Robustness.TurningAPartByWholeThetaStepsShiftsItsPoseGrid" fingerforge_design)
