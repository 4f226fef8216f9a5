"""The optimiser: the CasADi NLP of a chain of segments, its stage-ordered form and the solver backends (fatrop, IPOPT)."""
