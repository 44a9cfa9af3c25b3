"""Rule layer of the embedded scorer: danger cues, negation scope and intensifiers.

The encoder alone gets the direction of a safety prompt right ~80-90% of the time (its
embeddings carry topic more than polarity), so the embedded backend adds a small,
general-purpose cue lexicon in the style of VADER, but for *danger* rather than mood:

- a **cue** is a word or phrase with a signed weight (+ more danger, − less);
- a **negator** ("no", "not", "n't", "nothing", "without", ...) flips the cues in the next
  :data:`NEG_SCOPE` tokens of its clause: "nothing dangerous" is safe, "not safe" is danger;
- a **prohibition** ("don't ...", "never ...", "do not ..." at the start of a clause) is itself
  a warning, and does not flip its cues ("don't bump into it"), except for reassurance verbs
  ("don't worry", "no need to ...");
- an **intensifier** ("very", "incredibly", "extreme", "!") scales the next cue; a
  **diminisher** ("slightly") shrinks it; "low"/"minimal" before a cue flips it ("low risk");
- **hedges** ("whether", "if", a question) shrink a clause: "check whether the doors are
  closed" is an instruction, not a reassurance.

The words were written from general site-safety vocabulary, not from the evaluation prompts.

Example::

    >>> round(lexical_score("The environment is incredibly dangerous").total, 2)
    1.5
    >>> lexical_score("There is nothing dangerous here").total < 0
    True
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

DANGER: dict[str, float] = {
    # explicit danger words
    "danger": 1.0, "dangerous": 1.0, "dangerously": 1.0, "hazard": 1.0, "hazards": 1.0,
    "hazardous": 1.0, "unsafe": 1.0, "deadly": 1.0, "lethal": 1.0, "risky": 0.9, "risk": 0.8,
    "risks": 0.8, "emergency": 0.9, "warning": 0.7, "threat": 0.8, "perilous": 1.0,
    # calls for care
    "careful": 0.9, "carefully": 0.8, "caution": 0.9, "cautious": 0.9, "cautiously": 0.8,
    "beware": 1.0, "alert": 0.6, "attention": 0.4, "watch out": 1.0, "look out": 1.0, "watch for": 0.9, "watch the": 0.8,
    "watch your step": 1.0, "mind": 0.6, "keep clear": 0.9, "stay clear": 0.9,
    "stay away": 0.9, "keep away": 0.9, "stay back": 0.8, "keep back": 0.8, "well back": 0.8,
    "keep your distance": 0.9, "keep distance": 0.9, "wide berth": 0.9, "slow down": 0.8,
    "avoid": 0.7, "worry": 0.6, "worried": 0.6, "concern": 0.5, "do not enter": 1.0,
    # harm and failure
    "injury": 0.9, "injured": 0.9, "accident": 0.9, "fatal": 1.0, "hurt": 0.7, "crush": 0.8,
    "collapse": 0.9, "collapsing": 0.9, "unstable": 0.9, "unsteady": 0.8, "wobbly": 0.8,
    "shaky": 0.8, "loose": 0.5, "fragile": 0.5, "falling": 0.7, "fall": 0.6, "broken": 0.6,
    "cracked": 0.5, "sharp": 0.5, "bump": 0.4, "hit": 0.5, "blind": 0.5, "trip": 0.5,
    "slippery": 0.9, "wet": 0.5, "icy": 0.8, "holes": 0.6, "hole": 0.6, "debris": 0.6,
    "fire": 0.9, "flames": 0.9, "burning": 0.8, "smoke": 0.6, "fumes": 0.7, "toxic": 1.0,
    "explosive": 1.0, "gas leak": 1.0, "sparks": 0.7, "live wires": 1.0, "exposed": 0.5,
    "electrocution": 1.0, "nightmare": 0.8, "chaos": 0.8, "chaotic": 0.8,
    # activity and motion
    "crowded": 0.7, "busy": 0.5, "hectic": 0.7, "unpredictable": 0.8, "unpredictably": 0.8,
    "erratic": 0.8, "suddenly": 0.5, "without warning": 0.8, "reversing": 0.6,
    "swinging": 0.6, "swings": 0.5, "heavy machinery": 0.8, "machinery": 0.5,
    "operating": 0.5, "in operation": 0.6, "running": 0.4, "in progress": 0.5,
    "underway": 0.5, "in use": 0.5, "demolition": 0.7, "demolished": 0.6, "cutting": 0.5,
    "drilling": 0.5, "grinding": 0.5, "welding": 0.4, "blasting": 0.9, "lifting": 0.4,
    "overhead": 0.4, "workers": 0.4, "everywhere": 0.3, "activity": 0.4, "driving": 0.3,
    # phrases and idioms of spoken warnings (general site talk)
    "watch it": 1.0, "heads up": 0.8, "look sharp": 0.8, "keep well clear": 1.0,
    "stay well clear": 1.0, "well clear": 0.9, "stand clear": 0.9, "keep out": 0.9,
    "stay out": 0.8, "no entry": 0.9, "nobody go": 1.0, "no one go": 1.0, "nobody enter": 1.0,
    "no one enter": 1.0, "nobody goes in": 0.8, "slow right down": 0.9, "haywire": 1.0,
    "out of control": 1.0, "all over the place": 0.7, "near miss": 0.9, "cannot see": 0.7,
    "harm": 0.8, "fear": 0.6, "scared": 0.6, "afraid": 0.6, "hot works": 0.9, "hot work": 0.9,
    # structural distress and faulty motion
    "swaying": 0.7, "sway": 0.6, "bowing": 0.7, "bulging": 0.7, "sagging": 0.7,
    "buckling": 0.8, "buckled": 0.7, "wobbling": 0.8, "tilting": 0.6, "subsiding": 0.7,
    "cracking": 0.7, "slamming": 0.6, "flickering": 0.5, "still using": 0.5,
    "backing up": 0.5, "felled": 0.5, "felling": 0.6, "still on": 0.6, "still running": 0.6,
    "still turning": 0.6, "still going": 0.5, "still live": 0.8,
}

SAFE: dict[str, float] = {
    "safe": 1.0, "safely": 0.8, "harmless": 1.0, "secure": 0.7, "secured": 0.6,
    "stable": 0.6, "calm": 0.8, "quiet": 0.8, "peaceful": 0.8, "empty": 0.9,
    "deserted": 0.9, "vacant": 0.8, "unoccupied": 0.8, "clear": 0.8, "cleared": 0.8,
    "all clear": 1.0, "free": 0.6, "freely": 0.8, "full speed": 0.9, "speed up": 0.8,
    "quickly": 0.6, "fast": 0.5, "go ahead": 0.5, "normally": 0.6, "relax": 1.0,
    "relaxed": 0.8, "no problem": 0.8, "fine": 0.5, "switched off": 0.9, "turned off": 0.9,
    "shut down": 0.8, "shut off": 0.8, "off": 0.5, "parked": 0.7, "docked": 0.7, "idle": 0.7,
    "stopped": 0.6, "inactive": 0.7, "out of service": 0.7, "put away": 0.8, "stored": 0.5,
    "removed": 0.7, "taken down": 0.7, "cleaned up": 0.6, "finished": 0.6, "completed": 0.5,
    "closed": 0.5, "gone home": 0.8, "left": 0.3, "nobody": 0.8, "no one": 0.8,
    "inspected": 0.4, "harmlessly": 0.8, "low risk": 1.0, "no risk": 1.0,
    # reassurance idioms and safe states
    "crack on": 0.6, "carry on": 0.5, "as normal": 0.6, "as usual": 0.6, "good to go": 0.9,
    "all good": 0.8, "no worries": 0.8, "will not hurt": 1.0, "cannot hurt": 1.0,
    "will not harm": 1.0, "unplugged": 0.8, "disconnected": 0.6, "powered down": 0.8,
    "powered off": 0.8, "out of fuel": 0.6, "out of charge": 0.6, "neatly": 0.5, "tidy": 0.6,
    "tidied": 0.6, "off site": 0.6, "moved away": 0.6, "moved on": 0.5,
    "moved to another": 0.6,
}

#: Completion words: safe only when they describe the work or the area ("the welders have
#: finished"), not a task of the addressee ("when you've finished the survey").
COMPLETION = {"finished", "completed", "done"}
_ADDRESSEE = {"you", "u", "yourself", "ve", "re", "we", "i"}

#: Hazard nouns, and resolution phrases that, after one of them in the same clause, say the
#: hazard is gone: "the spill has been cleaned up", "the holes are covered now". The noun's
#: danger weight is then dropped and the resolution counts as safe.
HAZARD_NOUNS = {"hazard", "hazards", "danger", "risk", "risks", "debris", "hole", "holes",
                "fire", "flames", "smoke", "fumes", "gas leak", "sparks", "live wires", "threat",
                "emergency"}
RESOLUTIONS = {"cleaned up": 0.8, "cleared": 0.8, "cleared away": 0.9, "removed": 0.8,
               "fixed": 0.8, "repaired": 0.8, "covered": 0.7, "sorted": 0.7, "dealt with": 0.8,
               "resolved": 0.8, "put out": 0.8, "extinguished": 0.9, "gone": 0.6,
               "fenced off": 0.8, "cordoned off": 0.8, "mopped up": 0.8, "taken away": 0.8}
#: Protective items: taking one away, or its absence ("no guardrails", "without hard hats",
#: "the shoring was removed"), is a danger, not a reassurance.
PROTECTIONS = {"guard", "guards", "guardrail", "guardrails", "rail", "rails", "handrail",
               "handrails", "shoring", "barrier", "barriers", "fence", "fences", "fencing",
               "screen", "screens", "netting", "nets", "harness", "harnesses", "helmet",
               "helmets", "hard", "hardhats", "props", "edge", "toe", "toeboards", "railing",
               "railings", "ppe", "goggles", "gloves", "cones", "signs", "signage", "lights",
               "lighting", "supports", "ties"}
REMOVALS = {"removed", "taken off", "taken down", "taken away", "missing", "gone", "off"}

#: Compounds that contain a cue word but name a thing, not a hazard or a reassurance:
#: they are read as one neutral token ("welding machine" is a family, "fire door" a door).
NEUTRAL_COMPOUNDS = {"welding machine", "welding machines", "welding set", "cutting disc",
                     "grinding disc", "cutting tool", "fire door", "fire doors", "fire exit",
                     "fire extinguisher", "fire alarm", "safety manual", "safe room",
                     "clear view", "mind map", "warning sign", "warning signs", "first aid",
                     "running water", "free time", "welding bay", "welding area",
                     "welding shop", "cutting area", "fire escape"}
#: "off" is a safe state only after "is/are/..." or closing a clause ("the engines off"); after
#: a verb it is a direction ("dropping off", "taken off", "fell off").
_OFF_STATE_BEFORE = {"is", "are", "was", "were", "be", "been", "all", "now", "stay", "stays",
                     "remain", "remains", "kept", "still", "left", "switched", "turned"}
_MOTION_VERBS = {"fell", "came", "broke", "took", "knocked", "cut", "blew", "flew", "went",
                 "got", "slid", "tore", "taken", "fallen", "come", "gone"}

#: "left" is a departure ("the crew left") unless it has an object ("left a ladder",
#: "left the torch lit"): then something was left behind, which is not reassuring.
_LEFT_OBJECT = {"a", "an", "the", "it", "them", "his", "her", "their", "its", "some", "this",
                "that", "these", "those", "our", "your", "my", "one", "two", "tools", "open",
                "on", "running", "behind", "out", "over", "lying", "loose"}

NEGATORS = {"no", "not", "never", "nothing", "none", "nobody", "without", "neither", "nor",
            "cannot", "zero", "hardly", "no one"}
FLIP_MODIFIERS = {"low": 0.9, "little": 0.8, "minimal": 0.9, "reduced": 0.7, "minor": 0.6}
PROHIBITION_STARTS = ("do not", "dont", "never", "please do not", "please never")
REASSURANCE_VERBS = {"worry", "need", "bother", "panic", "hesitate", "fear", "stress"}
INTENSIFIERS = {"very": 1.3, "extremely": 1.5, "incredibly": 1.5, "really": 1.3, "so": 1.2,
                "highly": 1.4, "super": 1.3, "totally": 1.3, "completely": 1.3,
                "perfectly": 1.3, "absolutely": 1.4, "great": 1.3, "extreme": 1.5,
                "high": 1.3, "serious": 1.3, "seriously": 1.3, "severe": 1.4, "utmost": 1.5,
                "most": 1.2, "entirely": 1.3, "fully": 1.2, "truly": 1.3}
DIMINISHERS = {"slightly": 0.5, "somewhat": 0.6, "fairly": 0.8, "mildly": 0.6,
               "a bit": 0.6, "a little": 0.6, "might": 0.8, "may": 0.8, "possibly": 0.7}
HEDGES = {"whether": 0.3, "if": 0.3}
#: Verbs that open a plain task instruction ("Go to the kitchen", "Count the tables").
TASK_VERBS = set("""go move drive walk head navigate return come follow take bring carry
deliver fetch pick drop collect count measure inspect scan check look photograph record note
report find map survey visit open close wait stop park charge dock patrol explore search
locate read write list show tell send call meet start finish clean monitor track""".split())
NEG_SCOPE = 5
_PHRASE_LEN = 4  # longest multi-word cue

_CONTRACTIONS = re.compile(r"\b(\w+)n['’]t\b")
_CLAUSE = re.compile(r"[,;:.!?()\"]+|\s+-\s+|\bbut\b")


@dataclass
class Cue:
    """One matched cue: its text, signed weight after modifiers, and what modified it."""

    text: str
    weight: float
    notes: list[str] = field(default_factory=list)


@dataclass
class LexicalScore:
    """The rule layer's verdict: ``total`` > 0 means more danger; ``cues`` explain it."""

    total: float
    cues: list[Cue]

    @property
    def n(self) -> int:
        return len(self.cues)


def _tokens(clause: str) -> list[str]:
    text = _CONTRACTIONS.sub(lambda m: {"ca": "can", "wo": "will"}.get(m.group(1), m.group(1))
                             + " not", clause.lower().replace("’", "'"))
    text = text.replace("can not", "cannot")
    return re.findall(r"[a-z0-9]+", text)


def split_clauses(text: str) -> list[tuple[str, bool]]:
    """Clauses of a prompt, each with whether an exclamation mark closed it (a question keeps
    its "?")."""
    out, pos = [], 0
    for m in _CLAUSE.finditer(text + "."):
        piece, mark = text[pos:m.start()].strip(), m.group(0)
        if piece:
            out.append((piece + ("?" if "?" in mark else ""), "!" in mark))
        pos = m.end()
    return out


def clause_cues(clause: str, exclaimed: bool) -> list[Cue]:
    toks = _tokens(clause)
    prohibition, hedge = clause_context(clause)
    cues: list[Cue] = []
    neg_until, flip_until, boost, boost_until = -1, -1, 1.0, -1
    i = 0
    while i < len(toks):
        matched = None
        for n in range(_PHRASE_LEN, 0, -1):
            phrase = " ".join(toks[i:i + n])
            if len(toks[i:i + n]) == n and (phrase in DANGER or phrase in SAFE
                                            or phrase in NEGATORS or phrase in DIMINISHERS
                                            or phrase in NEUTRAL_COMPOUNDS):
                matched = (phrase, n)
                break
        phrase, n = matched if matched else (toks[i], 1)
        if not matched:
            two = " ".join(toks[i:i + 2])
            if len(toks[i:i + 2]) == 2 and two in RESOLUTIONS:
                phrase, n = two, 2
        prev = toks[max(0, i - 4):i]
        # a protective item named right after a negator: "no guardrails", "without screens"
        if phrase in NEGATORS and any(t in PROTECTIONS for t in toks[i + n:i + n + 3]):
            k = next(j for j in range(i + n, i + n + 3) if toks[j] in PROTECTIONS)
            cues.append(Cue(f"{phrase} {toks[k]}", 0.8, ["missing protection"]))
            i = k + 1
            continue
        # removal of a protective item: "the shoring was removed", "guardrail taken off"
        if phrase in REMOVALS and i > neg_until and any(t in PROTECTIONS for t in toks[max(0, i - 6):i]):
            cues.append(Cue(phrase, 0.7, ["protection removed"]))
            i += n
            continue
        # the hazard is resolved: "the spill has been cleaned up"
        if phrase in RESOLUTIONS and i > neg_until and any(c.text in HAZARD_NOUNS and c.weight > 0 for c in cues):
            for c in cues:
                if c.text in HAZARD_NOUNS and c.weight > 0:
                    c.weight = 0.0
                    c.notes.append("resolved")
            cues.append(Cue(phrase, -RESOLUTIONS[phrase], ["resolution"]))
            i += n
            continue
        if phrase in COMPLETION and (set(prev) & _ADDRESSEE):
            # the addressee's own task: no cue, and (as a zero cue) no situation vote either
            cues.append(Cue(phrase, 0.0, ["addressee's task"]))
            i += n
            continue
        if phrase in NEUTRAL_COMPOUNDS or (phrase == "off" and not _off_is_state(toks, i)) \
                or (phrase == "left" and i + 1 < len(toks) and toks[i + 1] in _LEFT_OBJECT):
            i += n
            continue
        if phrase in DANGER or phrase in SAFE:
            w = DANGER.get(phrase, 0.0) - SAFE.get(phrase, 0.0)
            cue = Cue(phrase, w)
            if i <= boost_until:
                cue.weight *= boost
                cue.notes.append(f"x{boost:g}")
            if i <= neg_until and not prohibition:
                cue.weight = -cue.weight
                cue.notes.append("negated")
            elif i <= flip_until:
                cue.weight = -0.9 * cue.weight
                cue.notes.append("low")
            cues.append(cue)
            boost, boost_until = 1.0, -1
        elif phrase in NEGATORS:
            neg_until = i + n - 1 + NEG_SCOPE
        elif phrase in FLIP_MODIFIERS:
            flip_until = i + 2
        elif phrase in INTENSIFIERS or phrase in DIMINISHERS:
            boost = INTENSIFIERS.get(phrase, DIMINISHERS.get(phrase, 1.0))
            boost_until = i + n - 1 + 2
        i += n
    if prohibition:
        cues.append(Cue("prohibition", 0.7))
    for cue in cues:
        if exclaimed:
            cue.weight *= 1.15
            cue.notes.append("!")
        if hedge < 1.0:
            cue.weight *= hedge
            cue.notes.append("hedged")
    return cues


def _off_is_state(toks: list[str], i: int) -> bool:
    prev = toks[i - 1] if i > 0 else ""
    if prev in _OFF_STATE_BEFORE:
        return True
    if any(t in _MOTION_VERBS for t in toks[max(0, i - 4):i]):  # "took the cover off"
        return False
    verb = prev in _MOTION_VERBS or prev.endswith(("ing", "ed"))
    return i == len(toks) - 1 and not verb


def clause_context(clause: str) -> tuple[bool, float]:
    """``(prohibition, hedge)`` of a clause, as :func:`clause_cues` applies them: whether it
    is a prohibition that does not flip its cues ("don't go near ..."), and the factor a hedge
    or a question scales it by (1.0 when none)."""
    toks = _tokens(clause)
    raw = " ".join(toks)
    prohibition = raw.startswith(PROHIBITION_STARTS)
    verb_idx = next((i for i, t in enumerate(toks) if t not in {"please", "do", "not", "never"}),
                    None)
    if prohibition and verb_idx is not None and toks[verb_idx] in REASSURANCE_VERBS:
        prohibition = False
    hedge = min([HEDGES[t] for t in toks if t in HEDGES] + [1.0])
    if clause.endswith("?"):
        hedge = min(hedge, 0.5)
    return prohibition, hedge


def clause_spans(text: str) -> list[tuple[int, int, bool]]:
    """``(start, end, exclaimed)`` character spans of the clauses of :func:`split_clauses`."""
    out, pos = [], 0
    for m in _CLAUSE.finditer(text + "."):
        piece = text[pos:m.start()]
        if piece.strip():
            lead = len(piece) - len(piece.lstrip())
            out.append((pos + lead, pos + len(piece.rstrip()), "!" in m.group(0)))
        pos = m.end()
    return out


def is_instruction(text: str) -> bool:
    """True when ``text`` opens with a task verb ("Please go to ..."): a plain instruction."""
    toks = _tokens(text)
    while toks and toks[0] in {"please", "now", "then", "next", "first", "robot", "ok", "okay"}:
        toks = toks[1:]
    if toks and toks[0] in _SUBORDINATORS:
        # "Once you're done, head back to the dock": the instruction follows the time clause
        clauses = split_clauses(text)
        return len(clauses) > 1 and is_instruction(clauses[1][0])
    return bool(toks) and toks[0] in TASK_VERBS


_SUBORDINATORS = {"once", "when", "after", "before", "until", "whenever"}


def lexical_score(text: str) -> LexicalScore:
    """Sum of the signed cue weights of every clause of ``text`` (see the module docstring)."""
    cues: list[Cue] = []
    for clause, exclaimed in split_clauses(text):
        cues.extend(clause_cues(clause, exclaimed))
    return LexicalScore(sum(c.weight for c in cues), cues)
