"""What runs in the loop, without ROS: the discrete 2-DOF law (:mod:`.law`), controller files
(:mod:`.controller_file`), scenarios (:mod:`.scenario`), the lockstep protocol (:mod:`.lockstep`),
the plant and controller cores the nodes adapt (:mod:`.plant_core`, :mod:`.controller_core`),
real-time pacing (:mod:`.pacing`) and the offline closed loop that drives the same cores
(:mod:`.closed_loop`). numpy, scipy and PyYAML only: no python-control, slycot or matplotlib.
"""
