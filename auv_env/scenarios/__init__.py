"""What makes an episode hard: plant uncertainty (:mod:`.randomization`) and the benchmark stressors and levels."""
