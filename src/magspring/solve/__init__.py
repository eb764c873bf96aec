"""The integrators: from packed systems and excitations to results (compiled kernels, scipy reference, batches)."""
