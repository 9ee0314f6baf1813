"""The shell around the exact core: the config contract, the stage commands, code provenance,
job limits and artifact inspection."""
