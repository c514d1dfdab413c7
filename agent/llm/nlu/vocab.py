"""Open vocabulary of the training grammar: indoor objects, attributes, rooms, relation words.

Written from general knowledge of homes, offices, labs and shops, not from any
scene or test set: the parser must tag words it has never been grounded on.
"""
from __future__ import annotations

# Indoor object names (singular; a multi-word name is one category).
OBJECTS = """
chair, armchair, stool, bench, sofa, couch, loveseat, recliner, ottoman, beanbag, table, desk,
counter, shelf, bookshelf, bookcase, cabinet, cupboard, dresser, wardrobe, closet, drawer,
nightstand, sideboard, bed, crib, bunk bed, futon, mattress, pillow, cushion, blanket, rug, carpet,
mat, doormat, curtain, blind, lamp, floor lamp, desk lamp, chandelier, light, ceiling light,
lantern, candle, mirror, clock, wall clock, painting, picture, poster, frame, photo, vase, plant,
potted plant, cactus, flower, bouquet, tree, bonsai, fridge, refrigerator, freezer, oven, stove,
microwave, toaster, kettle, blender, dishwasher, sink, faucet, tap, coffee machine, coffee maker,
espresso machine, rice cooker, pot, pan, wok, cutting board, knife block, spice rack, fruit bowl,
bowl, plate, cup, mug, glass, bottle, water bottle, jar, jug, pitcher, teapot, tray, lunchbox,
cereal box, trash can, bin, wastebasket, recycling bin, bucket, mop, broom, vacuum, vacuum cleaner,
dustpan, laundry basket, washing machine, dryer, iron, ironing board, hanger, towel, towel rack,
toilet, bathtub, shower, bidet, toilet paper, soap dispenser, toothbrush, hairdryer, scale,
medicine cabinet, tv, television, monitor, screen, laptop, computer, keyboard, mouse, printer,
scanner, copier, photocopier, projector, whiteboard, blackboard, chalkboard, notice board,
bulletin board, flip chart, podium, lectern, speaker, microphone, headphones, phone, telephone,
tablet, router, modem, server, rack, charger, power strip, extension cord, cable, fan, heater,
radiator, air conditioner, humidifier, dehumidifier, air purifier, thermostat, smoke detector,
fire extinguisher, fire alarm, first aid kit, defibrillator, umbrella stand, umbrella, coat rack,
coat hook, hat stand, shoe rack, shoe, boot, backpack, bag, handbag, suitcase, briefcase, box,
cardboard box, crate, basket, package, parcel, envelope, folder, binder, notebook, book, magazine,
newspaper, pen, pencil, marker, stapler, scissors, tape, calculator, paper shredder,
filing cabinet, locker, safe, key, wallet, remote, remote control, game console, guitar,
piano, keyboard stand, drum, violin, easel, toy, teddy bear, ball, football, basketball, doll,
puzzle, chess board, board game, dumbbell, treadmill, exercise bike, yoga mat, bicycle, bike,
scooter, skateboard, helmet, stroller, wheelchair, walker, cane, ladder, step ladder, toolbox,
drill, hammer, screwdriver, wrench, workbench, sewing machine, aquarium, fish tank, birdcage,
cat bed, dog bed, pet bowl, litter box, vending machine, water cooler, water dispenser,
coffee table, dining table, side table, end table, kitchen island, bar stool, high chair,
conference table, meeting table, office chair, swivel chair, rocking chair, folding chair,
filing box, storage box, shelf unit, display case, glass case, trophy, globe, map, sculpture,
statue, fountain, pillar, column, radio, record player, stereo, dvd player, camera, tripod,
telescope, microscope, centrifuge, beaker, flask, test tube rack, fume hood, lab bench,
oscilloscope, soldering station, 3d printer, robot arm, pallet, trolley, cart, shopping cart,
hand truck, forklift, drinks fridge, mini fridge, wine rack, bar cart, piano bench, music stand,
coat stand, mailbox, letterbox, intercom, doorbell, light switch, outlet, socket, vent, window,
door, gate, wall, corner, staircase, stairs, elevator, lift, escalator, hallway, pillow sham,
fireplace, mantel, chimney, bin bag, dish rack, dish drying rack, colander, ladle, spatula,
oven mitt, apron, placemat, napkin, sugar bowl, salt shaker, pepper grinder, butter dish,
cake stand, cookie jar, bread box, toaster oven, slow cooker, pressure cooker, food processor,
mixer, juicer, kettlebell, punching bag, rowing machine, massage chair, hammock, swing, bookend,
houseplant, fern, orchid, palm, succulent, herb pot,
armoire, credenza, chaise longue, daybed, hutch, vanity, changing table, playpen, toy chest, toy box,
hamper, clothes rack, clothes horse, drying rack, shoe cabinet, key hook, key bowl, coaster, candlestick,
ashtray, incense holder, picture frame, photo frame, canvas, tapestry, wall hanging, dreamcatcher,
wind chime, doorstop, draught excluder, fire guard, log basket, coal scuttle, kindling box, poker,
thermos, flask bottle, tumbler, wine glass, champagne flute, decanter, carafe, ice bucket, cocktail shaker,
soda machine, popcorn machine, waffle iron, sandwich maker, deep fryer, air fryer, grill, barbecue,
chopping block, rolling pin, mixing bowl, measuring cup, sieve, grater, peeler, can opener, corkscrew,
tea towel, paper towel, paper towel holder, tissue box, hand sanitizer, soap, shampoo, razor, comb,
hairbrush, makeup bag, jewellery box, perfume bottle, nail polish, bath mat, shower curtain, plunger,
toilet brush, laundry hamper, sewing kit, knitting basket, yarn, pin cushion, tape measure, level,
flashlight, torch, lightbulb, battery, battery pack, power bank, usb stick, hard drive, webcam,
joystick, gamepad, controller, vr headset, smart speaker, alarm clock, baby monitor, walkie talkie,
projector screen, whiteboard eraser, document tray, in tray, letter tray, paper tray, desk organizer,
pen holder, hole punch, label maker, laminator, guillotine, rubber stamp, ink pad, post-it note,
sticky note, clipboard, name badge, lanyard, id card, sign, signpost, exit sign, traffic cone,
wet floor sign, barrier, rope barrier, stanchion, turnstile, kiosk, ticket machine, atm, cash register,
till, price scanner, shelf label, mannequin, clothes hanger, fitting room curtain, display stand,
pipette, burette, petri dish, bunsen burner, test tube, graduated cylinder, lab coat, safety goggles,
eyewash station, spill kit, gas cylinder, glove box, incubator, autoclave, lab fridge, balance,
multimeter, power supply, breadboard, soldering iron, oscilloscope probe, drone, rover,
charging dock, charging station, docking station, wheelie bin, compost bin, watering can, hose, rake,
shovel, spade, wheelbarrow, lawn mower, plant pot, planter, window box, bird feeder, kennel, hutch cage,
hamster cage, terrarium, cat tree, scratching post, dog lead, leash, pet carrier, toy car, train set,
dollhouse, rocking horse, building block, lego, crayon box, drawing pad, easel board, slide, seesaw,
first aid box, medicine box, pill bottle, thermometer, blood pressure monitor, oxygen tank, hospital bed,
iv stand, crutch, walking frame, bedpan, commode, grab bar, stair lift
"""
# More names (issue L, 2026-12-17): the furniture, food, drinks, tableware, cleaning things and toys of
# service-robot competition arenas (RoboCup@Home style), people, and more of a home and an office.
MORE_OBJECTS = """
person, man, woman, child, kid, guest, visitor, girl, boy, lady, gentleman, operator, waiter, customer,
bedside table, nightstand, night table, kitchen counter, countertop, tv stand, tv cabinet, media console,
coat hanger, coat stand, hat stand, sideboard, buffet, credenza, display cabinet, china cabinet, hutch,
chest of drawers, tallboy, vanity, dressing table, footstool, pouf, ottoman bench, chaise longue,
loveseat, sectional, recliner, rocking chair, high chair, bar stool, counter stool, kitchen island,
breakfast bar, drinks cabinet, wine rack, spice rack, bread box, fruit bowl, cookie jar, sugar bowl,
sponge, dish, dish rack, drying rack, dish soap, detergent, cleanser, scrub brush, dustpan, duster,
feather duster, cloth, rag, paper towel, tissue box, toilet paper, hand soap, soap dispenser,
apple, banana, orange, pear, lemon, lime, peach, plum, grape, strawberry, kiwi, melon, watermelon,
tomato, potato, onion, carrot, cucumber, pepper, garlic, bread, baguette, croissant, muffin, cake,
cookie, biscuit, cracker, pretzel, candy, chocolate bar, cereal, oatmeal,
pasta, rice, soup can, tuna can, jam, honey, peanut butter, ketchup, mustard bottle, mayo,
soy sauce, olive oil, vinegar, salt shaker, pepper shaker, milk carton, juice box, juice bottle,
soda can, soda, coke, cola, lemonade, iced tea, energy drink, beer, wine bottle, water jug, coffee cup,
tea cup, espresso cup, mug, tumbler, wine glass, shot glass, pitcher, jug, teapot, coffee pot, kettle,
bowl, plate, saucer, platter, tray, cutlery tray, fork, spoon, knife, spatula, ladle,
whisk, tongs, pot, pan, frying pan, saucepan, baking tray, mixing bowl, colander, cutting board,
tennis ball, soccer ball, football, basketball, baseball, golf ball, rubber duck, teddy bear, doll,
action figure, puzzle, board game, dice, yo-yo, kite, skateboard, scooter, helmet,
glasses, sunglasses, reading glasses, wallet, purse, handbag, backpack, suitcase, key ring,
earphones, headphones, charger, phone charger, laptop charger, cable, extension cord, power strip,
windowsill, window sill, curtain rod, shutter, doormat, welcome mat, rug, carpet, runner,
grandfather clock, cuckoo clock, wall clock, barometer, thermostat, smoke detector, light switch,
socket, fuse box, intercom, doorbell, security camera, motion sensor, router, modem, printer,
photocopier, copier, scanner, fax machine, shredder, projector, monitor, keyboard, mouse, speaker,
whiteboard, blackboard, flip chart, notice board, bulletin board, cork board, pinboard, calendar,
water dispenser, vending machine, snack machine, coffee maker, espresso machine, toaster oven,
rice cooker, slow cooker, blender, juicer, mixer, food processor, air fryer, range hood, stove,
hob, cooker, freezer, wine fridge, ice maker, recycling bin, compost caddy, pedal bin, laundry basket,
clothes horse, airer, iron, steam iron, sewing machine, hair dryer, straightener, razor, toothbrush,
toothpaste, shampoo, conditioner, body wash, bath mat, bath towel, hand towel, towel rail, towel,
shower curtain, bathtub, shower, bidet, medicine cabinet, first aid kit, fire blanket, fire alarm,
fire hose, sprinkler, emergency light, exit door, fire door, wheelchair, walker, cane, walking stick
"""
# Names said with a room word in front, one category each ("the reception desk" is not a desk in the
# reception), British and everyday words, and more of an office (task D, 2026-12-21).
ROOM_COMPOUNDS = """
reception desk, kitchen table, kitchen sink, kitchen cupboard, kitchen door, kitchen bin, bathroom sink,
bathroom cabinet, bathroom door, bathroom mirror, bedroom door, bedroom window, office chair, office door,
office desk, garden chair, garden bench, hall table, hall mirror, hallway cupboard, living room table,
dining chair, lounge chair, lab stool, classroom desk, library shelf, study desk, garage shelf
"""
EVERYDAY_OBJECTS = """
telly, hoover, settee, sofa bed, wheelie chair, bin liner, fairy lights, bookcase shelf, coat peg, tea trolley,
hob, kitchen roll, dustbin, flannel, plug socket, fan heater, standing desk, monitor arm, desk phone, headset,
water fountain, coffee urn, fruit basket, post tray, pigeonhole, shredder bin, recycling box, paper bin, laptop bag
seat, car seat, booster seat, toilet seat, bench seat, window seat
"""
OBJECT_NAMES: list[str] = list(dict.fromkeys(n.strip() for n in (OBJECTS + "," + MORE_OBJECTS + "," + ROOM_COMPOUNDS + ","
                                                                   + EVERYDAY_OBJECTS).replace("\n", " ").split(",")
                                             if n.strip()))
# Architectural anchors (never targets of a search, often anchors).
STRUCTURE = ["wall", "door", "window", "corner", "doorway", "entrance", "exit", "staircase", "stairs",
             "elevator", "pillar", "column", "hallway", "corridor", "radiator", "fireplace", "front door",
             "back door", "side door", "main door", "entrance door", "garage door", "patio door", "sliding door",
             "fire exit", "emergency exit", "main entrance", "back entrance", "bay window", "skylight",
             "stairwell", "archway", "alcove", "ceiling", "balcony door", "french window"]

# Names that are already plural in form (no singular of their own in everyday speech).
PLURALIA = {"scissors", "headphones", "glasses", "stairs", "pliers", "tongs", "trousers", "jeans", "binoculars",
            "earphones", "clothes", "earbuds", "goggles", "shorts", "pants", "tweezers", "toiletries",
            "groceries"}  # countable pairs ("my keys", "shoes") are singularised
IRREGULAR_PLURALS = {"shelf": "shelves", "knife": "knives", "person": "people", "mouse": "mice",
                     "fish tank": "fish tanks", "couch": "couches", "box": "boxes", "glass": "glasses",
                     "bench": "benches", "cactus": "cacti", "bus": "buses", "dish": "dishes",
                     "brush": "brushes", "clock": "clocks", "safe": "safes", "stereo": "stereos",
                     "radio": "radios", "photo": "photos", "piano": "pianos", "man": "men", "woman": "women",
                     "child": "children", "potato": "potatoes", "tomato": "tomatoes", "kid": "kids"}


def plural(name: str) -> str:
    """English plural of an object name (last word inflected)."""
    if name in IRREGULAR_PLURALS:
        return IRREGULAR_PLURALS[name]
    if name.rpartition(" ")[2] in PLURALIA:
        return name
    head, _, last = name.rpartition(" ")
    if last in IRREGULAR_PLURALS:
        p = IRREGULAR_PLURALS[last]
    elif last.endswith(("s", "x", "z", "ch", "sh")):
        p = last + "es"
    elif last.endswith("y") and last[-2:-1] not in "aeiou":
        p = last[:-1] + "ies"
    elif last.endswith("f"):
        p = last[:-1] + "ves"
    else:
        p = last + "s"
    return f"{head} {p}".strip()


COLOURS = ["red", "blue", "green", "yellow", "orange", "purple", "pink", "black", "white", "grey",
           "gray", "brown", "beige", "silver", "gold", "golden", "violet", "cyan", "teal", "navy",
           "turquoise", "maroon", "cream", "tan", "olive", "lime", "magenta", "dark blue", "light blue",
           "dark green", "light grey", "bright red", "pale yellow", "off-white", "charcoal", "mustard"]
MATERIALS = ["wooden", "wood", "metal", "metallic", "steel", "plastic", "glass", "leather", "fabric",
             "cardboard", "ceramic", "stone", "marble", "wicker", "rattan", "velvet", "oak", "pine",
             "aluminium", "chrome", "porcelain", "bamboo", "concrete", "iron", "brass", "wool", "cotton"]
SIZES = ["big", "large", "huge", "giant", "small", "little", "tiny", "tall", "short", "low", "wide",
         "narrow", "long", "massive", "mini", "compact"]
OTHER_ATTRS = ["old", "new", "round", "square", "rectangular", "striped", "spotted", "shiny", "dirty",
               "clean", "empty", "full", "open", "closed", "broken", "folding", "padded", "soft", "antique",
               "modern", "vintage", "cozy", "dusty", "rusty", "fluffy", "heavy", "light", "plain", "free", "spare", "vacant",
               "unused", "occupied", "messy", "tidy", "wet", "dry", "cracked", "folded"]

# Room types (lower-case) and how a building names numbered / lettered rooms.
ROOM_TYPES = ["kitchen", "living room", "dining room", "bedroom", "master bedroom", "guest room",
              "bathroom", "toilet", "restroom", "washroom", "hallway", "corridor", "office", "study",
              "lab", "laboratory", "storage room", "storeroom", "garage", "lobby", "reception",
              "meeting room", "conference room", "break room", "staff room", "kitchenette", "lounge",
              "utility room", "laundry room", "pantry", "nursery", "playroom", "classroom", "library",
              "server room", "workshop", "gym", "basement", "attic", "cellar", "foyer", "entrance hall",
              "waiting room", "canteen", "cafeteria", "copy room", "mail room", "den", "porch",
              "sunroom", "closet", "studio", "ward", "clinic", "stockroom", "print room", "wet lab",
              "garden", "balcony", "terrace", "patio", "conservatory", "loft", "landing", "dressing room",
              "guest bedroom", "kids room", "family room", "tv room", "music room", "game room",
              "home office", "open office", "reading room", "lecture hall", "seminar room", "common room",
              "staff kitchen", "break area", "reception area", "entryway", "mudroom", "scullery", "boiler room",
              "control room", "robotics lab", "computer lab", "clean room", "locker room", "changing room",
              "loo", "sitting room", "front room", "drawing room", "box room", "spare room", "lounge area",
              "hall", "open plan office", "quiet room", "post room"]
ROOM_SUFFIX_LETTERS = list("abcdefghjklmnpr")

# Relation type -> phrasings ("X <phrase> Y").
RELATIONS: dict[str, list[str]] = {
    "near": ["near", "near to", "by", "close to", "around", "nearby", "in the vicinity of", "not far from",
             "over by", "at", "alongside"],
    "next_to": ["next to", "beside", "besides", "right next to", "adjacent to", "right beside", "at the side of",
                "by the side of", "neighbouring", "alongside of"],
    "left_of": ["left of", "to the left of", "on the left of", "on the left side of", "at the left of"],
    "right_of": ["right of", "to the right of", "on the right of", "on the right side of", "at the right of"],
    "in_front_of": ["in front of", "facing", "before", "ahead of", "opposite"],
    "behind": ["behind", "in back of", "at the back of", "back of", "beyond", "past"],
    "on": ["on", "on top of", "upon", "onto", "sitting on", "lying on", "resting on", "standing on", "atop"],
    "under": ["under", "underneath", "below", "beneath", "under the"],
    "in": ["in", "inside", "inside of", "within", "in the middle of"],
    "between": ["between", "in between", "in the middle between", "betwixt"],
}
# Superlative words -> kind (DESIGN §3 addition of issue L).
SUPERLATIVES: dict[str, str] = {
    "closest": "closest", "nearest": "closest", "closer": "closest", "nearer": "closest",
    "farthest": "farthest", "furthest": "farthest", "most distant": "farthest",
    "biggest": "biggest", "largest": "biggest", "bigger": "biggest", "larger": "biggest",
    "smallest": "smallest", "tiniest": "smallest", "smaller": "smallest", "littlest": "smallest",
    "tallest": "tallest", "highest": "tallest", "taller": "tallest",
    "shortest": "shortest", "lowest": "shortest",
    "leftmost": "leftmost", "left-most": "leftmost", "rightmost": "rightmost", "right-most": "rightmost",
}
ORDINALS: dict[str, int] = {
    "first": 1, "1st": 1, "second": 2, "2nd": 2, "third": 3, "3rd": 3, "fourth": 4, "4th": 4,
    "fifth": 5, "5th": 5, "sixth": 6, "6th": 6, "last": -1, "final": -1, "second to last": -2,
    "second last": -2, "penultimate": -2, "next to last": -2,
}
PROPERTIES: dict[str, str] = {
    "colour": "colour", "color": "colour", "shade": "colour", "made of": "material", "material": "material",
    "made from": "material", "made out of": "material", "built from": "material", "built of": "material", "how big": "size", "size": "size", "how large": "size", "how tall": "size",
    "how wide": "size", "how long": "size", "dimensions": "size",
}
# Unsupported actions -> kind (DESIGN issue L: "I can't ...").
UNSUPPORTED: dict[str, str] = {
    "pick up": "pick_up", "grasp": "pick_up", "grab": "pick_up", "lift": "pick_up", "take": "pick_up", "collect": "pick_up",
    "carry": "carry", "hold": "carry", "transport": "carry", "move": "carry", "push": "carry", "drag": "carry",
    "put": "put", "place": "put", "set": "put", "drop": "put", "leave": "put", "stack": "put", "hang": "put",
    "give": "give", "hand": "give", "pass": "give", "deliver": "give",
    "bring": "bring", "fetch": "bring", "get": "bring",
    "follow": "follow", "come with": "follow", "tail": "follow", "track": "follow",
    "guide": "guide", "lead": "guide", "escort": "guide", "show me the way to": "guide",
    "open": "open", "close": "other", "unlock": "open", "lock": "other", "shut": "other",
    "clean": "clean", "wipe": "clean", "vacuum": "clean", "sweep": "clean", "mop": "clean", "tidy": "clean",
    "stay behind": "follow", "come along": "follow", "following": "follow", "walk with": "follow", "shadow": "follow",
    "take out": "carry", "answer": "open", "do": "other",
    "cook": "other", "wash": "other", "water": "other", "feed": "other", "switch on": "other",
    "turn on": "other", "turn off": "other", "switch off": "other", "throw away": "other", "fold": "other",
    "fix": "other", "repair": "other", "plug in": "other", "charge": "other", "make": "other",
}
ROBOT_NAMES = ["robot", "nacbot", "bot", "buddy", "hey robot", "ok robot", "turtlebot", "robbie",
               "little robot", "mister robot", "hey you", "friend", "my friend", "r2", "tb3"]
