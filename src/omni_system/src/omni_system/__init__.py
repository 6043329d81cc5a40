"""System-level helpers of the omni stack: the record and analysis of a goal run (run_record),
the simulator's lockstep client (sim_client) and the CUnet test bench (cunet_harness)."""
