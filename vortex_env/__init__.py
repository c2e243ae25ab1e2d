"""vortex_env: a Gymnasium simulator of tethered vortex-adhesion climbing robots."""
