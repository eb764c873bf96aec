"""Files in and out: run configs and the public builder of systems, road readers, results and the sweep store."""
