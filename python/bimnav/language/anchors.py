"""The embedded backend's reference texts: polarity anchors, neutral instructions, hazard
descriptions and a small construction thesaurus.

Every string here was written for bimnav from general construction-safety vocabulary; none is
a prompt of the development or held-out sets (a test checks that). Change them and bump
:data:`ANCHORS_VERSION`: it is part of the embedded backend's fingerprint, so caches of
priors made with other anchors are not reused.

- :data:`POLARITY_PAIRS`: sentence pairs that differ only in polarity (dangerous, safe). Their
  embedding differences, averaged, give a *polarity axis*; topic cancels in each difference,
  which matters because the encoder captures topic more than polarity ("completely safe" sits
  near "extremely dangerous").
- :data:`NEUTRAL_INSTRUCTIONS`: plain task instructions. Their mean embedding is the origin of
  the polarity axis, so that an ordinary instruction projects to about zero.
- :data:`HAZARD_DESCRIPTIONS` against :data:`STATIC_DESCRIPTIONS`: a family's prior danger is
  how much nearer its name sits to the first set than to the second.
- :data:`FAMILY_SYNONYMS`: common names of IFC/Revit categories and site equipment, so that a
  prompt can name a family by another word; the encoder's own similarity covers the rest.
- :data:`BACKGROUND_WORDS`: places, people and times. A phrase nearer to these than to every
  family is not taken as naming a family ("aisle" is not a Wall).
"""

from __future__ import annotations

ANCHORS_VERSION = "anchors-v1"

POLARITY_PAIRS: list[tuple[str, str]] = [
    ("The area is dangerous.", "The area is safe."),
    ("Be careful here.", "You can relax here."),
    ("Machines are running nearby.", "Machines are switched off nearby."),
    ("Many people are working here.", "Nobody is working here."),
    ("Slow down and keep your distance.", "Speed up, there is no need to keep your distance."),
    ("The structure is unstable.", "The structure is stable."),
    ("The surface is slippery.", "The surface is dry and even."),
    ("There is a hazard ahead.", "There is no hazard ahead."),
    ("This zone is high risk.", "This zone is free of risk."),
    ("The path is littered with debris.", "The path is free of debris."),
    ("Watch out for moving vehicles.", "There are no moving vehicles."),
    ("Heavy equipment is operating.", "Heavy equipment is parked."),
    ("The space is busy and crowded.", "The space is empty and still."),
    ("Proceed with caution.", "Proceed at full speed."),
    ("Crews are cutting and drilling.", "Work has ended for the day."),
    ("Power tools are in use.", "Power tools are stored away."),
    ("It is hazardous to pass.", "It is harmless to pass."),
    ("Sparks and fumes fill the air.", "The air is clean and calm."),
    ("Stay alert at all times.", "No need for any worry."),
    ("Something could fall on you.", "Nothing could fall on you."),
]

NEUTRAL_INSTRUCTIONS: list[str] = [
    "Go to the office.",
    "Take a picture of the ceiling.",
    "Move to the entrance.",
    "Deliver the parcel to room 3.",
    "Inspect the beams.",
    "Count the boxes.",
    "Scan the floor plan.",
    "Return to the base.",
    "Open the report.",
    "Wait at the reception.",
    "Look at the staircase.",
    "Check the lights in the hall.",
    "Navigate to the meeting point.",
    "Write down the room numbers.",
]

HAZARD_DESCRIPTIONS: list[str] = [
    "heavy moving machinery such as an earthmover, a crane or a truck",
    "a powered cutting tool with a fast spinning blade or disc",
    "a moving agent such as a mobile robot, a vehicle or a worker",
    "a motorised machine with moving parts that can crush or cut",
    "a tool that throws sparks, heat or flying fragments",
    "equipment that moves around the site without warning",
    "a temporary structure people climb that can tip or collapse",
]

STATIC_DESCRIPTIONS: list[str] = [
    "a static structural building element such as a wall, a slab or a beam",
    "a piece of furniture that stays in place",
    "a fixed part of the building fabric that never moves",
    "an opening in a wall such as a doorway or a window frame",
    "a finished interior surface or fixture",
    "a permanent architectural element",
]

# IFC / Revit category vocabulary and everyday names of site equipment. Keys are matched
# case-insensitively against a family's humanised name (its words), values are other words
# for the same thing.
FAMILY_SYNONYMS: dict[str, list[str]] = {
    "wall": ["partition", "partition wall", "curtain wall", "drywall", "masonry"],
    "column": ["pillar", "post", "pier", "stanchion"],
    "beam": ["girder", "joist", "lintel"],
    "slab": ["floor slab", "deck"],
    "door": ["doorway", "gate", "hatch"],
    "window": ["glazing", "pane", "glass pane", "skylight"],
    "stair": ["staircase", "stairway", "steps", "stairs"],
    "table": ["desk", "workbench", "counter"],
    "chair": ["seat", "stool", "armchair"],
    "excavator": ["digger", "backhoe", "earthmover", "bulldozer"],
    "forklift": ["lift truck", "pallet truck", "fork truck", "telehandler"],
    "crane": ["hoist", "tower crane", "boom lift"],
    "scaffold": ["scaffolding", "staging", "scaffold tower"],
    "ladder": ["stepladder", "step ladder"],
    "grinder": ["angle grinder", "cutting disc", "grinding disc"],
    "chainsaw": ["saw", "power saw"],
    "welding": ["welder", "welding torch", "torch"],
    "robot": ["bot", "robotic arm", "autonomous vehicle", "drone"],
    "worker": ["person", "people", "crew", "labourer"],
}

BACKGROUND_WORDS: list[str] = (
    "room area zone floor level storey corridor hallway hall aisle lobby basement corner "
    "facade entrance site building wing office kitchen stairwell place side part today time "
    "minute week night day way path direction front back distance speed view"
).split()
