"""The REST service: a thin FastAPI layer that validates specs, enqueues jobs and reads their results.
It never runs simulations (workers do) and never imports the numerical engine."""
