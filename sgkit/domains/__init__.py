"""Problem sources: domains written for sgkit and loaders for published benchmark formats.

``blocks`` generates the "many blocks in small piles" problems of PLOI's experiments
(thesis 3.2); ``pddlgym`` finds PDDLGym's folders (:func:`sgkit.pddl.load` reads them);
``sgplan`` makes the SGPlan benchmark of AI2-THOR rooms (thesis 3.1); ``house`` joins those
rooms into building-scale houses with Taskography-style tasks (the future work of thesis
section 5); ``taskography`` loads Taskography's own problems in real Gibson buildings.
"""
