"""The physics floor: magnet force laws and vectorised statics, springs, transducers (imports nothing above it)."""
