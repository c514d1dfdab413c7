"""Word lists of the rules grammar: fillers, categories, attributes, relations, numbers, units."""
from __future__ import annotations

from agent.core import wording as _wording

# Filler and politeness tokens removed anywhere (they never carry meaning for the robot).
FILLER_WORDS = {
    "um", "umm", "uh", "uhh", "uhm", "er", "erm", "hmm", "hm", "mm", "ah", "oh", "eh", "whoa", "wow",
    "please", "pls", "plz", "kindly", "okay", "ok", "alright", "yeah", "yep", "yup", "hey", "robot",
    "buddy", "bot", "dude", "mate", "now", "just", "actually", "basically", "so", "well", "quickly",
    "slowly", "carefully", "gently", "again", "real", "bitte",
}
# Multi-word fillers / politeness, removed where they appear (longest first).
FILLER_PHRASES = [
    "i would like you to", "i would love it if you could", "i would love it if you", "i want you to",
    "i need you to", "would you mind", "would you please", "could you please", "can you please",
    "will you please", "could you", "can you", "would you", "will you", "go ahead and",
    "i think that", "i think", "i guess", "think", "you might have to", "you might want to",
    "you have to", "you need to", "you should", "you will want to", "you will have to",
    "you will need to", "you are going to", "you gotta", "you can", "try to", "maybe", "you know",
    "i mean", "if you can", "if you could", "if possible", "for me", "thank you", "thanks",
    "right now", "real quick", "when you get a chance", "let us", "lets", "like",
]
# Contractions expanded before anything else.
CONTRACTIONS = {
    "what's": "what is", "where's": "where is", "it's": "it is", "that's": "that is",
    "there's": "there is", "here's": "here is", "who's": "who is", "how's": "how is",
    "you'll": "you will", "it'll": "it will", "i'll": "i will", "i'm": "i am", "you're": "you are",
    "we're": "we are", "they're": "they are", "don't": "do not", "doesn't": "does not",
    "didn't": "did not", "can't": "can not", "cannot": "can not", "won't": "will not",
    "isn't": "is not", "aren't": "are not", "i'd": "i would", "you'd": "you would",
    "let's": "let us", "i've": "i have", "you've": "you have", "haven't": "have not",
    "wanna": "want to", "gonna": "going to", "gotta": "got to", "y'all": "you",
}
# Speech-recognition confusions fixed everywhere (token -> token).
ASR_ALWAYS = {
    "write": "right", "rite": "right", "wright": "right", "rght": "right", "rigth": "right",
    "lef": "left", "leftt": "left", "blew": "blue", "bleu": "blue", "grey": "grey", "gray": "grey",
    "degrease": "degrees", "degres": "degrees", "degree's": "degrees", "decrees": "degrees",
    "hault": "halt", "freez": "freeze", "frieze": "freeze",
    "forwards": "forward", "foward": "forward", "fwd": "forward", "backwards": "backward",
    "coach": "couch", "tabel": "table", "tabl": "table", "chare": "chair", "cheer": "chair",
    "dore": "door", "dour": "door", "windo": "window", "widow": "window", "soffa": "sofa",
    "sopha": "sofa", "frige": "fridge", "kitchin": "kitchen", "kichen": "kitchen",
    "hallways": "hallway", "hal": "hall", "corridoor": "corridor", "elevater": "elevator",
    "metre": "meter", "metres": "meters", "centimetre": "centimeter", "centimetres": "centimeters",
    "meeters": "meters", "meter's": "meters", "threw": "through", "strait": "straight",
    "streight": "straight", "straigt": "straight", "rotat": "rotate", "tern": "turn",
    "colour": "color", "thru": "through", "u-turn": "uturn",
}
# Confusions fixed only after certain words (previous token -> {token: fix}).
ASR_AFTER = {
    "turn": {"lift": "left", "laughed": "left", "write": "right"},
    "the": {"read": "red", "lift": "left", "write": "right"},
    "a": {"read": "red"},
    "go": {"too": "to", "two": "to"},
    "drive": {"too": "to", "two": "to"},
    "move": {"too": "to", "two": "to"},
    "head": {"too": "to", "two": "to"},
    "your": {"lift": "left"},
    "to": {"lift": "left"},
}
ASR_BEFORE = {"the": {"too": "to", "two": "to", "bye": "by", "buy": "by"}}  # next token -> {token: fix}

DETERMINERS = {"the", "a", "an", "my", "your", "our", "that", "this", "those", "these", "some", "any",
               "his", "her", "their", "its"}

COLOURS = {"red", "blue", "green", "yellow", "orange", "purple", "pink", "black", "white", "grey",
           "brown", "beige", "silver", "gold", "golden", "violet", "cyan", "teal", "navy"}
MATERIALS, SIZES = _wording.MATERIALS, _wording.SIZES  # the one copy (agent.core.wording)

ROOMS = ["living room", "dining room", "bedroom", "bathroom", "kitchen", "hallway", "office",
         "lobby", "lab", "laboratory", "study", "garage", "entrance", "corridor"]
ROUTE_NOUNS = {"hallway", "hall", "corridor", "aisle", "corner", "intersection", "junction",
               "crossroad", "crossroads", "elevator", "end", "floor", "stairs", "staircase", "bend",
               "way", "path"}

# Category nouns the grammar knows (others are accepted as said; grounding decides).
CATEGORIES = {
    "table", "chair", "box", "door", "window", "sofa", "couch", "bed", "plant", "fridge",
    "refrigerator", "shelf", "bookshelf", "bookcase", "cabinet", "desk", "lamp", "tv", "television",
    "monitor", "screen", "laptop", "computer", "cup", "mug", "bottle", "ball", "bin", "counter",
    "sink", "toilet", "oven", "microwave", "backpack", "bag", "book", "key", "phone", "person",
    "wall", "stool", "bench", "armchair", "rug", "carpet", "picture", "painting", "clock",
    "dresser", "drawer", "crate", "package", "parcel", "basket", "bucket", "vase", "cone",
    "printer", "whiteboard", "board", "trash", "can", "stove", "bathtub", "shower", "mirror",
    "pillow", "cushion", "toy", "robot", "dog", "cat", "man", "woman", "kid", "child", "cart",
    "unicorn", "pot", "suitcase", "wardrobe", "closet", "nightstand", "speaker", "fan", "heater",
    "radiator", "sign", "extinguisher", "locker", "trolley", "pallet", "barrel",
}
COMPOUND_CATEGORIES = {
    "coffee table", "dining table", "side table", "office chair", "trash can", "garbage can",
    "waste bin", "recycling bin", "tv stand", "night stand", "book shelf", "fire extinguisher",
    "potted plant", "water bottle", "arm chair", "filing cabinet", "kitchen counter",
    "traffic cone", "coat rack", "washing machine",
}
# Words that name the same kind of thing (grounding uses them before embeddings).
SYNONYMS = {
    "couch": "sofa", "settee": "sofa", "refrigerator": "fridge", "television": "tv",
    "bookcase": "bookshelf", "book shelf": "bookshelf", "arm chair": "armchair",
    "garbage can": "trash can", "waste bin": "trash can", "bin": "trash can", "package": "box",
    "parcel": "box", "crate": "box", "carton": "box", "screen": "monitor", "doorway": "door",
    "entrance": "door", "exit": "door", "houseplant": "plant", "potted plant": "plant",
    "flower": "plant",
    # everyday and British names of the same things (what people call them, not what perception reports)
    "telly": "tv", "tele": "tv", "tv set": "tv", "television set": "tv", "loveseat": "sofa", "chesterfield": "sofa",
    "dustbin": "trash can", "rubbish bin": "trash can", "wastebasket": "trash can", "litter bin": "trash can",
    "cupboard": "cabinet", "rucksack": "backpack", "knapsack": "backpack", "footstool": "stool",
    "tumbler": "cup", "cellphone": "phone", "mobile": "phone", "handset": "phone", "telephone": "phone",
    "workbench": "bench", "work bench": "bench", "worktable": "table", "work table": "table",
    "loo": "toilet", "lavatory": "toilet", "wc": "toilet",  # the fixture and its room: going to the fixture is both
    "fridge freezer": "fridge",  # not "desk": a desk is its own kind (scenes have both); "the desk" never means a table
}
IRREGULAR_PLURALS = {"people": "person", "men": "man", "women": "woman", "children": "child",
                     "feet": "foot", "shelves": "shelf", "knives": "knife", "leaves": "leaf"}
NOT_PLURAL = {"glass", "bus", "canvas", "lens", "series", "chassis", "stairs", "alias", "gas",
              "this", "is", "was", "has", "his", "its", "us", "yes", "plus", "always", "across",
              "towards", "afterwards", "backwards", "forwards", "less", "grass", "mattress", "press",
              "status", "apparatus", "corps", "crossroads"}

# Relation phrases, longest first, -> DESIGN relation.type.
RELATIONS = [
    ("to the left of", "left_of"), ("on the left of", "left_of"), ("on the left side of", "left_of"),
    ("to the right of", "right_of"), ("on the right of", "right_of"),
    ("on the right side of", "right_of"), ("in front of", "in_front_of"),
    ("in back of", "behind"), ("at the back of", "behind"), ("on top of", "on"),
    ("next to", "next_to"), ("close to", "near"), ("near to", "near"), ("close by", "near"),
    ("right next to", "next_to"), ("inside of", "in"), ("left of", "left_of"),
    ("right of", "right_of"), ("beside", "next_to"), ("besides", "next_to"),
    ("alongside", "next_to"), ("near", "near"), ("nearby", "near"), ("by", "near"),
    ("behind", "behind"), ("on", "on"), ("atop", "on"), ("above", "on"), ("under", "under"),
    ("underneath", "under"), ("below", "under"), ("beneath", "under"), ("inside", "in"),
    ("in", "in"), ("within", "in"), ("at", "near"), ("between", "between"), ("facing", "in_front_of"),
]
RELATION_TYPES = {"near", "next_to", "left_of", "right_of", "in_front_of", "behind", "on", "under",
                  "in", "between"}

ORDINALS = {"first": 1, "1st": 1, "second": 2, "2nd": 2, "third": 3, "3rd": 3, "fourth": 4,
            "4th": 4, "fifth": 5, "5th": 5, "sixth": 6, "6th": 6, "last": -1, "final": -1}
SUPERLATIVES = {"leftmost": "left", "rightmost": "right", "nearest": "near", "closest": "near",
                "farthest": "far", "furthest": "far"}

NUMBER_WORDS = {
    "zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
    "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14,
    "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19, "twenty": 20,
    "thirty": 30, "forty": 40, "fourty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80,
    "ninety": 90, "hundred": 100, "couple": 2, "few": 3,
}
# unit word -> (DESIGN unit, factor to that unit)
UNITS = {
    "m": ("m", 1.0), "meter": ("m", 1.0), "meters": ("m", 1.0), "cm": ("m", 0.01),
    "centimeter": ("m", 0.01), "centimeters": ("m", 0.01), "mm": ("m", 0.001),
    "millimeter": ("m", 0.001), "millimeters": ("m", 0.001), "foot": ("m", 0.3048),
    "feet": ("m", 0.3048), "ft": ("m", 0.3048), "inch": ("m", 0.0254), "inches": ("m", 0.0254),
    "yard": ("m", 0.9144), "yards": ("m", 0.9144), "step": ("m", 0.3), "steps": ("m", 0.3),
    "deg": ("deg", 1.0), "degree": ("deg", 1.0), "degrees": ("deg", 1.0), "°": ("deg", 1.0),
    "radian": ("deg", 57.29577951308232), "radians": ("deg", 57.29577951308232),
    "rad": ("deg", 57.29577951308232),
}

# Verbs -> coarse role. Gerunds and past forms map to the base verb.
NAV_VERBS = {"go", "drive", "move", "head", "walk", "navigate", "come", "get", "proceed", "travel",
             "roll", "approach", "visit", "return", "run", "take", "bring", "lead", "guide", "make",
             "reach", "stop", "park", "wait", "stand", "position", "continue", "follow"}
VERB_FORMS = {
    "going": "go", "goes": "go", "went": "go", "driving": "drive", "moving": "move",
    "heading": "head", "walking": "walk", "navigating": "navigate", "coming": "come",
    "rotating": "rotate", "turning": "turn", "spinning": "spin", "backing": "back",
    "finding": "find", "searching": "search", "looking": "look", "visiting": "visit",
    "stopping": "stop", "approaching": "approach", "returning": "return", "pivoting": "pivot",
    "reversing": "reverse", "rolling": "roll", "traveling": "travel", "travelling": "travel",
    "describing": "describe", "telling": "tell", "made": "make", "took": "take",
}
MOTION_VERBS_ROTATE = {"turn", "rotate", "spin", "pivot", "yaw", "swivel", "twist"}
FIND_VERBS = {"find", "search", "seek", "locate", "hunt", "explore"}
MANIPULATION_VERBS = {"pick", "grab", "lift", "carry", "fetch", "hold", "push", "open", "close",
                      "throw", "bring", "hand", "give", "put", "place", "clean"}

STOP_WORDS = {"stop", "halt", "freeze", "abort", "pause", "stay", "enough", "cease", "quit", "estop",
              "e-stop", "brake", "whoa", "wait"}
STOP_PHRASES = ["emergency stop", "hold on", "hold it", "hold up", "stand still", "do not move",
                "stop moving", "stop right there", "cancel that", "cancel it", "cancel", "never mind",
                "nevermind", "forget it", "forget that", "stay put", "stay there", "stay where you are",
                "wait a second", "wait a moment", "stop stop", "that is enough", "one moment",
                "one second", "not so fast", "stop the robot", "kill motors"]

# Common English function words: an utterance with none of these nor any lexicon word is not English.
ENGLISH_WORDS = {
    "i", "you", "me", "it", "is", "are", "am", "be", "the", "a", "an", "to", "of", "and", "or", "in",
    "on", "at", "for", "with", "what", "where", "who", "why", "how", "when", "which", "do", "does",
    "did", "can", "could", "would", "will", "should", "there", "here", "this", "that", "my", "your",
    "we", "they", "not", "no", "yes", "hello", "hi", "thanks", "thank", "good", "bye", "tell",
    "know", "see", "look", "want", "need", "like", "about", "up", "down", "out", "over", "from",
    "have", "has", "any", "some", "all", "name", "joke", "weather", "day", "time", "morning",
    "evening", "afternoon", "night", "great", "nice", "cool", "awesome", "sorry", "help", "love",
    "was", "were", "if", "then", "than", "very", "much", "many", "something", "anything", "thing",
    "things", "please", "let", "explain", "work", "works", "world", "capital", "robot", "happy",
    "sad", "fine", "doing", "ever", "sure", "idea", "maybe", "why", "because", "one", "get",
}
GREETINGS = {"hello", "hi", "hey", "greetings", "howdy", "yo", "hiya", "morning", "evening"}
THANKS = {"thanks", "thank", "cheers", "appreciate", "appreciated", "great", "awesome", "perfect",
          "nice", "cool", "wonderful"}
QUESTION_WORDS = {"what", "who", "why", "how", "when", "which", "whose", "whom", "is", "are", "do",
                  "does", "did", "can", "could", "would", "will", "should", "tell", "explain"}

# Words the robot understands but does not go looking for on its own: living things
# move (a map search is no use), toys of fantasy creatures are not building contents,
# and structure is everywhere. "go to the unicorn" then asks instead of exploring.
UNSEARCHABLE = {"unicorn", "person", "man", "woman", "child", "kid", "cat", "dog", "robot", "wall"}

# Head nouns of room names: "meeting room", "storage room 2", "office a", "lounge 1".
ROOM_HEADS = {"room", "office", "kitchen", "bedroom", "bathroom", "lounge", "lab", "laboratory", "hallway",
              "corridor", "storeroom", "nook", "lobby", "study", "garage", "hall", "foyer", "pantry",
              "closet", "workshop", "toilets", "restroom", "cafeteria", "canteen", "library"}


def is_room(name: object) -> bool:
    """A room name: a known room, or words ending in a room head noun, optionally numbered."""
    words = str(name or "").replace("_", " ").lower().split()
    if not words:
        return False
    if " ".join(words) in ROOMS:
        return True
    if len(words) >= 2 and (words[-1].isdigit() or (len(words[-1]) == 1 and words[-1].isalpha())):
        words = words[:-1]
    return bool(words) and words[-1] in ROOM_HEADS and len(words) <= 3
