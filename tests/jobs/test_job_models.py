"""The job state machine: the documented lifecycle and nothing else."""
from jobs.models import ACTIVE, TERMINAL, TRANSITIONS, JobState, sources


def test_lifecycle_matches_the_contract():
    q, r, c, s, f, x = (JobState.QUEUED, JobState.RUNNING, JobState.CANCELLING, JobState.SUCCEEDED,
                        JobState.FAILED, JobState.CANCELLED)
    assert TRANSITIONS[q] == {r, x}
    assert TRANSITIONS[r] == {s, f, c, q}
    assert TRANSITIONS[c] == {x, s, f}
    assert all(not TRANSITIONS[t] for t in TERMINAL)
    assert ACTIVE | TERMINAL == set(JobState) and not ACTIVE & TERMINAL


def test_sources_invert_the_table():
    for target in JobState:
        assert set(sources(target)) == {s for s, ts in TRANSITIONS.items() if target in ts}
    assert sources(JobState.QUEUED) == (JobState.RUNNING,)
