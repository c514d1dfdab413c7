"""Talk of the training grammar around or instead of a request: chat, capability questions, statements,
non-requests (negated, hypothetical, reported), step connectives, request wrappers, asides and answers.

Split from frames.py (the per-class request frames) so each module holds one idea. {C} is a whole request
clause, {T} a target, {X} a name that carries no slot. Written from how people talk, not from any test set.
"""
from __future__ import annotations

CAPABILITIES = ["what can you do", "what are your capabilities", "what are you able to do", "how can you help me",
                 "what kind of things can you do", "what commands do you understand", "help", "what are you good for",
                 "what can i ask you", "what are your skills", "what can you help with", "what are your abilities",
                 "what do you know how to do", "what tasks can you do", "tell me what you can do",
                 "what can i tell you to do", "what are your functions", "what features do you have",
                 "how do i use you", "what are you capable of", "can you help me", "what is it you can do",
                 "what can you do for me", "list your capabilities", "what commands are there", "instructions please",
                 "what can i say to you", "what jobs can you do", "how do you work"]
CHAT = ["hello", "hi", "hi there", "good morning", "good evening", "how are you", "how are you doing",
         "thank you", "thanks", "thanks a lot", "good job", "well done", "nice work", "you're great",
         "what's your name", "who are you", "who made you", "who built you", "tell me a joke",
         "what's the weather like", "what time is it", "what day is it", "what is the capital of france",
         "what is 2 plus 2", "how old are you", "do you like music", "what's the meaning of life",
         "how fast can you go", "what sensors do you have", "how does your planner work", "what is a*",
         "what is a turtlebot", "what is ros", "how do you see", "are you a robot", "do you have feelings",
         "goodbye", "bye", "see you later", "good night", "nice to meet you", "i'm bored", "sing me a song",
         "what's up", "you're funny", "sorry", "my bad", "that's cool", "awesome", "okay", "ok thanks",
         "what is your battery level", "how do you know where you are", "what's a costmap", "what is slam",
         "how do you avoid obstacles", "what language do you speak", "can you hear me", "are you listening",
         "i like you", "you're slow", "what is the speed limit", "who is your creator", "what can i call you",
         "how tall are you", "what's your favourite colour", "tell me something interesting", "what's new",
         "explain how you navigate", "how does the camera work", "what is the time", "where were you made",
         "what is lidar", "tell me about yourself", "what's the date today", "lol", "hmm", "interesting"]
SEPS = ["then", "and then", "after that", "and", "afterwards", ", then", "next", "followed by", "and after that",
         "once you're there", "when you get there", "then after that", ", and then", "and finally", "finally",
         "after which", "and also", "plus", "once done", "when done", "and next", "later"]
NEG = ["don't {C}", "do not {C}", "never {C}", "please don't {C}", "you don't need to {C}", "no need to {C}",
        "there's no need to {C}", "don't you dare {C}", "you shouldn't {C}", "i don't want you to {C}",
        "you mustn't {C}", "don't ever {C}", "i never asked you to {C}", "stop trying to {C}", "do not ever {C}",
        "you don't have to {C}", "i don't need you to {C}", "not {C}", "you won't {C}", "let's not {C}"]
HYPO = ["what would happen if i told you to {C}", "if i said {C}, what would you do", "what does '{C}' mean",
         "can you explain '{C}'", "what if i asked you to {C}", "suppose i told you to {C}",
         "would you {C} if i asked", "imagine i said {C}", "what happens when someone says {C}",
         "is '{C}' a valid command", "how would you {C}", "how do you {C}", "could you {C} in theory",
         "if you were to {C}, how long would it take", "what would you do if i said '{C}'",
         "what do you do when i say {C}", "hypothetically, {C}", "in a story, the robot had to {C}"]
REPORTED = ["she said {C}", "he said {C}", "my friend told me to {C}", "someone said {C}", "the sign says '{C}'",
             "my boss wants to know if you can {C}", "they told me to {C}", "he asked me to {C}",
             "the note says {C}", "yesterday you had to {C}", "the manual says '{C}'", "the label reads '{C}'",
             "my son keeps saying {C}", "the instructions say to {C}", "last time i told you to {C}",
             "i heard someone tell you to {C}", "the poster says {C}", "in the video the robot said {C}"]

# ---- second pass (issue L): more ways of saying each, written from how people talk.
CAPABILITIES += ["what are you for", "what can you do exactly", "what do you do", "what are your features",
                 "what can you help me with", "what things can you do", "what are the things you can do",
                 "show me what you can do", "what can you do around here", "what commands do you know",
                 "how can i use you", "what should i ask you", "what do you understand", "what can you understand",
                 "explain what you can do", "give me a list of what you can do", "what's possible with you",
                 "what are you programmed to do", "what is your job", "what are you here for",
                 "can you tell me what you can do", "what kind of commands can i give", "what help can you give"]

# Chat about anything: greetings, statements and general questions; no request to move.
CHAT += ["how's your day", "how was your day", "good afternoon", "hey there", "hiya", "morning", "yo", "hello robot",
         "i'm back", "i'm home", "i'm going to lunch", "i'm tired", "i'm hungry", "it's cold in here",
         "it's hot today", "it's raining", "the meeting starts at three", "my name is anna", "call me bob",
         "that was fast", "that was quick", "you did great", "great job", "not bad", "perfect", "cool",
         "oh no", "oops", "whatever", "no thanks", "yes", "no", "maybe", "sure", "of course",
         "what's your favourite food", "do you dream", "are you alive", "can you think", "are you smart",
         "what is love", "how many legs does a spider have", "who won the world cup", "how far is the moon",
         "what is the boiling point of water", "who wrote hamlet", "how do i cook rice", "what's two times three",
         "what is the square root of 16", "what's the news", "tell me a story", "tell me a fun fact",
         "do you know any jokes", "can you sing", "can you dance", "what's your job", "where do you live",
         "what do you eat", "do you sleep", "are you happy", "do you get tired", "i love you", "i hate mondays",
         "this is fun", "this is boring", "you're awesome", "you are a good robot", "bad robot", "silly robot",
         "what's the wifi password", "when is lunch", "what's for dinner", "is it going to rain",
         "how do you charge", "how long does your battery last", "what is a kettle", "what is an ottoman",
         "what's a credenza", "what is a fume hood used for", "why is the sky blue", "what is gravity",
         "how does a fridge work", "what is a robot", "what is artificial intelligence", "who invented the telephone"]
CHAT_FRAMES = ["what do you think about {X}", "do you like {X}", "tell me about {X}", "what is {X}", "who is {X}",
               "i like {X}", "i love {X}", "i don't like {X}", "have you heard of {X}", "what do you know about {X}",
               "let's talk about {X}", "what's your opinion on {X}", "explain {X} to me", "is {X} good"]
CHAT_TOPICS = ["music", "football", "paris", "the weather", "history", "pizza", "quantum physics", "dinosaurs",
               "the moon", "cats", "dogs", "chess", "coffee", "tea", "movies", "books", "jazz", "robots",
               "python", "machine learning", "the ocean", "space", "mars", "the olympics", "cooking", "gardening",
               "shakespeare", "einstein", "the internet", "summer", "winter", "christmas", "birthdays", "sushi"]
# Statements about things in the building: talk, not requests.
STATEMENTS = ["{T} is nice", "i like {T}", "i love {T}", "{T} is broken", "i bought {TI}", "that {T0} is ugly",
              "there's {TI} {RL}", "{T} is in {R}", "i put {T} {REL}", "we need a new {T0}", "{T} looks old",
              "my mother gave me {T}", "{T} is mine", "someone moved {T}", "i just cleaned {T}"]

# Leading clauses of a sequence's first step ("once you get to the door, turn left").
SEQ_LEAD = ["once you get to {T}", "when you reach {T}", "after you've been to {T}", "once you're at {T}",
            "when you arrive at {T}", "as soon as you reach {T}", "after you get to {T}", "when you get to {T}",
            "after going to {T}", "once you have reached {T}"]
SEPS_REORDER = ["but before that", "but first", "before that", "but before you do that", "though first",
                "but before doing that"]
SEPS += [",", ", and", "; then", "and when you get there", "then once you're there", "and once you've done that",
         "after you've done that", "subsequently", "afterward", "thereafter", "and after", "and afterwards",
         "and when you're there", "then when you're done", "once you're done", "as soon as you're there",
         "and right after that", "and last", "lastly", "and then after that", "then,", "after this",
         "when that's done", "and once there", "and from there", "from there", "then from there"]
SEQ_TAILS = ["and stop there", "and wait there", "and stay there", "and then stop", "and wait for me there"]
# Requests that sound like refusals or hypotheticals but are requests ("don't worry, just go ...").
REQ_WRAP = ["don't worry, just {C}", "no worries, {C}", "don't forget to {C}", "don't hesitate to {C}",
            "never mind that, {C}", "forget that, {C}", "no need to wait, {C}", "you can {C}", "you may {C}",
            "now you can {C}", "go ahead and {C}", "feel free to {C}", "you're allowed to {C}", "i want you to {C}",
            "it's ok to {C}", "it's fine, {C}", "don't be shy, {C}", "don't wait, {C}", "i've decided: {C}"]

# Answers to "which one?" / "should I?": fragments with no object name of their own.
ANSWER_NP = ["the {O} one", "{O} one", "the {O}", "that one", "this one", "the one {REL}", "the {O} one {REL}",
             "the {A} one", "{A} one", "the {A} one please", "i mean the {O} one", "uh the {A} one", "the one on the {D}",
             "the {D} one", "{O}", "the {O} please", "go to the {O} one", "the {O} one, thanks", "the {A} one i think"]
ANSWER_YN = ["yes", "no", "yes please", "nope", "yeah", "yep", "sure", "no thanks", "neither", "none of them",
             "neither of them", "not that one", "no, neither", "none", "yes do it", "ok yes", "no don't", "correct",
             "that's right", "exactly", "right", "affirmative", "negative", "nah", "uh huh", "yes that one"]

# A request with a negated side condition or an emphatic repeat is still the request ("turn left, don't hit
# the wall", "I said stop"): the condition's words carry no slot.
REQ_EMPHATIC = ["i said {C}", "like i said, {C}", "i told you, {C}", "again, {C}", "i repeat, {C}", "as i said, {C}",
                "i said, {C}", "come on, {C}", "for the last time, {C}", "i'm telling you to {C}"]
CONSTRAINT_TAILS = ["don't hit the wall", "but don't hit anything", "and don't bump into {X}", "but don't go through {X}",
                    "without touching {X}", "and avoid {X}", "but don't crash", "careful not to hit {X}",
                    "don't take too long", "but not too fast", "and don't knock over {X}", "not the other way",
                    "not backwards", "not left", "not right", "don't go near {X}", "but stay away from {X}",
                    "and mind {X}", "watch out for {X}", "but don't stop on the way", "and don't get lost",
                    "not through {X}", "but not into {X}", "don't touch {X}", "but not the {Y} one"]

# ---- third pass (issue L, task L6, 2026-12-22): remarks beside a request, sentences as steps.
# Remarks said before or after a request: about the speaker, the day, or things ("{X}": a name, no slot)
ASIDE_BEFORE = ["i'm tired", "my back hurts today", "my knees are bad today", "i'm expecting a parcel",
                "it's getting late", "it's getting dark in here", "the kids are asleep", "we have guests tonight",
                "i'm cooking dinner", "i can't see very well", "it's so noisy in here", "the light's broken",
                "the meeting is about to start", "i'm in a hurry", "i've got a headache", "the phone's ringing",
                "my friend is arriving soon", "the plumber is coming later", "it's cold today", "i'm bored",
                "that's lovely", "oh that's great", "thanks for that", "good, that worked", "right, that's done",
                "okay, i've changed my mind", "sorry to bother you", "i hope you're well", "oh dear", "oh no",
                "the delivery is here", "someone's at the door", "i think i heard something", "hmm, let me think",
                "the cat's been asleep on {X} all day", "i left my {X} there", "i left my {X} over there",
                "the {X} is broken again", "i just bought a new {X}", "somebody moved the {X}",
                "there's a funny noise coming from the {X}", "the {X} has been making a noise", "my {X} is missing",
                "i spilled something on the {X}", "the {X} looks dirty", "we need a new {X}",
                "i can't reach the {X}", "my mum gave me the {X}", "the dog was chewing the {X}",
                "i'm looking for my {X}", "i dropped my {X} earlier", "i was sitting on the {X}",
                "the {X} is where i keep my things", "there's a {X} in the way", "the {X} is ugly",
                "we just painted the {X}", "you did well with the {X}", "i think i left the {X} on",
                "i'm not feeling great", "my eyes aren't what they were", "i'm on the phone",
                "we're having dinner soon", "the guests are coming", "it's raining again"]
ASIDE_AFTER = ["i think i left my {X} there", "i think my {X} is there", "i fancy a cup of tea", "i need something there",
               "i want to check something", "i want to see if the {X} is there", "the {X} might be there",
               "the dog lost it", "the cat hid it", "i dropped it", "it's lovely and warm there", "it's nicer there",
               "i'll meet you there", "i'll be there in a minute", "we need to check the {X}", "my {X} is over there",
               "because the {X} is there", "because i need to see it", "so i can see you", "so i can find you",
               "so i can check the {X}", "i want to show you something", "that's where the party is",
               "the light is better there", "i need to read", "i can't find it anywhere", "it's urgent",
               "it's for the demo", "it's for a test", "i'm testing you", "just to see if you can",
               "the {X} is blocking the hall", "don't worry about the {X}", "the kids left their {X} there",
               "it's been a long day", "thanks a lot", "you're a star", "thank you dear", "no rush",
               "i'll explain later", "we're running late", "i'm going out soon", "the meeting starts soon",
               "someone's waiting there", "the boss wants you there", "it's time", "there's a visitor"]
ASIDE_SEPS = [". ", ", ", "! ", " - ", "... ", "; ", ", so ", " so ", ", anyway, ", ". so ", ". anyway, ", ". okay, ",
              ". right, ", ". now ", ", but ", ". but ", " but ", ". please ", ", please "]
ASIDE_SEPS_AFTER = [", ", ". ", " - ", ", because ", " because ", " as ", ", since ", ". ", "! ", " cos ", ", i mean ",
                    "; ", " ", "... ", ", you see, ", ". oh and "]
# a sequence said in sentences of its own ("Turn around. Go to the door.")
SEPS += [".", ". then", ". after that,", ". next,", ". then,", "! then", ". and then", ". after that", ". next",
         ". once there,", ". when you get there,", ". afterwards,", ". finally,", "? then", ". also,", ". and"]
# capabilities asked as skills or tricks
CAPABILITIES += ["what tricks can you do", "what are you good at", "what's your skill set", "what skills have you got",
                 "what functions do you support", "what special powers do you have", "what are you able to help with",
                 "so what can you actually do", "what else can you do", "what sort of jobs do you do",
                 "what are your talents", "what are you capable of doing", "what do you do exactly"]
