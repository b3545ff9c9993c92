"""A study folder as the report sees it: its runs with their traces, read
and normalised once; the configurations in the order the study lists them,
the UAV counts, and the runs of each configuration on each count (a group:
one row of most tables, one curve of each figure).
"""
import os

from deconflict_tools.report.normalised import normalise
from deconflict_tools.study_files import checkpoints_of


class Group:
    """The runs of one configuration on one UAV count."""

    def __init__(self, label, uavs, runs):
        self.label, self.uavs, self.runs = label, uavs, runs


def groups_of(runs):
    """(labels in the runs' order, sorted UAV counts, groups by count then label)."""
    labels, counts, members = [], set(), {}
    for r in runs:
        if r.label not in labels:
            labels.append(r.label)
        counts.add(r.uavs)
        members.setdefault((r.label, r.uavs), []).append(r)
    counts = sorted(counts)
    groups = [Group(lab, n, members[(lab, n)]) for n in counts for lab in labels if (lab, n) in members]
    return labels, counts, groups


class Study:
    """The runs of DIR (study_files.read_runs and read_traces), normalised
    (normalised.normalise), with what the report's sections share."""

    def __init__(self, folder, study, runs, orphans, torn):
        self.folder, self.study, self.runs = folder, study, runs
        self.orphans, self.torn = orphans, torn  # trace rows of no run; files whose torn last line was dropped
        self.name = study.get("name", os.path.basename(os.path.abspath(folder)))
        self.labels, self.counts, self.groups = groups_of(runs)
        self.budget = max(max(r.evaluations for r in runs), 1.0)
        self.max_wall = max(max(r.wall_s for r in runs), 1e-6)
        self.checkpoints, self.time_checkpoints, self.iteration_checkpoints = checkpoints_of(study, self.budget)
        normalise(runs)
