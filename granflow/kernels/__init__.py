"""Step kernels: the numpy reference force evaluation (compiled kernels plug in beside it)."""
