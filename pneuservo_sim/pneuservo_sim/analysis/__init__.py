"""What reads a run afterwards, without ROS: bags (:mod:`.reader`, :mod:`.writer`, :mod:`.cdr`),
the metrics of steps, load events and whole runs (:mod:`.metrics`, :mod:`.run_metrics`), the
tracking-envelope check (:mod:`.envelope`) shared with the QFT design, and the typed result
with its markdown table (:mod:`.result`).
"""
