"""System-level helpers of the omni stack: the record and analysis of a goal run."""
