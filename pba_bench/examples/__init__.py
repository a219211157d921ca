"""Examples of a user's own code: an env registered on import, and potentials for gymnasium's CartPole."""
