"""Monte Carlo campaigns over the model's uncertain parameters (issue 18; in progress)."""
