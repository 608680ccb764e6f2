"""Durable job queue and workers: a SQLite (WAL) job table, per-job folders, and a supervisor that runs
each job in its own child process through an executor interface."""
