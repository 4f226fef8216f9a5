"""The checks: the verifier (sampled and exact per piece) and its interval certificate."""
