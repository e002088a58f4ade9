"""Chamber-pressure feedback: the two-measurement loop, its search and its certificate.

* :mod:`.config`: the ``pressure`` section of a case in design.yaml;
* :mod:`.loop`: the linear two-loop closed loops of a whole plant set (time responses, margins at
  both loop-breaking points);
* :mod:`.search`: the choice of the pressure feedback around a committed position law;
* :mod:`.certificate`: what is certified, on which set, and the controller file it goes into.
"""
