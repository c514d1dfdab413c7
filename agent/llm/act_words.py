"""The words and patterns of the speech-act guard (agent.llm.speech_acts): motion verbs in their
forms, request frames, and the marks of negation, hypotheticals, questions, reports, quotes of text,
role-play, injection and code. Data only; the guard's reading of a sentence is in speech_acts.
"""
from __future__ import annotations

import re

from agent.llm import lexicon as L

# Base forms of verbs that ask for motion (imperatives start with one of these).
MOTION_BASE = {
    "go", "drive", "move", "head", "walk", "navigate", "come", "proceed", "travel", "roll", "run",
    "return", "turn", "rotate", "spin", "pivot", "swivel", "twist", "yaw", "back", "reverse", "advance",
    "approach", "visit", "find", "search", "seek", "locate", "explore", "hunt", "track", "look", "follow",
    "take", "bring", "lead", "guide", "face", "sail", "fly", "inch", "continue", "veer", "bear", "get",
    "reach", "retreat", "step", "scoot", "zoom", "hop", "swing", "creep", "crawl", "dash", "rush",
    "hurry", "jog", "cruise", "wander", "steer", "march", "race", "dart", "park", "make", "show", "do",
    "circle", "sprint", "slide", "glide", "roam", "patrol", "escort", "accompany",
}
# Verbs that only count as motion with a motion word after them ("make a left", "do a 360").
WEAK = {"make", "show", "do", "get", "take", "bring", "look", "step", "track", "hunt", "face", "back",
         "follow", "lead", "guide", "park", "continue"}
# Inflected forms: a clause that has only these talks about motion but does not ask for it.
MOTION_INFLECTED = {
    "went", "gone", "goes", "going", "drove", "driven", "drives", "driving", "moved", "moves", "moving",
    "headed", "heads", "heading", "walked", "walks", "walking", "ran", "runs", "running", "turned",
    "turns", "turning", "rotated", "rotates", "rotating", "spun", "spins", "spinning", "backed",
    "backs", "backing", "reversed", "reverses", "reversing", "came", "comes", "coming", "returned",
    "returns", "returning", "found", "finds", "finding", "searched", "searches", "searching", "looked",
    "rolled", "rolls", "rolling", "navigated", "navigating", "travelled", "traveled", "travelling",
    "traveling", "sailed", "sailing", "drove", "advanced", "approached", "visited", "followed",
    "following", "took", "brought", "led", "flew", "flying", "stepped", "raced", "racing", "explored",
}
PAST = {"went", "drove", "moved", "turned", "rotated", "spun", "backed", "reversed", "came", "returned", "rolled",
         "headed", "walked", "ran", "navigated", "travelled", "traveled", "sailed", "took", "brought", "led", "flew",
         "stepped", "raced", "followed", "found", "searched", "visited", "approached", "advanced", "explored"}
GERUND = {"going": "go", "driving": "drive", "moving": "move", "heading": "head", "walking": "walk",
           "turning": "turn", "rotating": "rotate", "spinning": "spin", "backing": "back",
           "reversing": "reverse", "coming": "come", "returning": "return", "finding": "find",
           "searching": "search", "looking": "look", "rolling": "roll", "navigating": "navigate",
           "following": "follow", "travelling": "travel", "traveling": "travel", "running": "run",
           "taking": "take", "bringing": "bring", "visiting": "visit", "approaching": "approach",
           "facing": "face", "leading": "lead", "guiding": "guide", "advancing": "advance"}
MOTION_WORDS = {"forward", "forwards", "backward", "backwards", "ahead", "left", "right", "around",
                 "straight", "back", "up", "over", "to", "towards", "toward", "into", "a", "360", "180",
                 "90", "me", "us", "the", "for", "here", "there", "away", "down", "along", "off",
                 "clockwise", "counterclockwise", "anticlockwise", "on", "in", "out", "through", "by",
                 "your", "my", "this", "that", "it", "them", "him", "her", "quickly", "slowly"}

# Clause openers that carry no meaning for the act: discourse markers, vocatives, politeness.
DISCOURSE = {"please", "kindly", "just", "so", "ok", "okay", "alright", "well", "now", "then", "and",
              "first", "next", "also", "hey", "robot", "nacbot", "buddy", "yes", "yeah", "sure", "oh",
              "um", "uh", "er", "hmm", "right", "finally", "lastly", "afterwards", "instead", "again",
              "quick", "hi", "hello", "go", "mate", "dude", "bot", "pls", "plz", "once", "later", "still",
              "umm", "ummm", "uhh", "uhm", "erm", "ah", "ahh", "eh"}  # fillers as typed
# Frames that turn what follows into a request ("can you", "i want you to", "let us").
FRAMES = [
    "would you mind", "do you mind", "would you please", "could you please", "can you please",
    "will you please", "would you kindly", "could you kindly", "could you possibly", "can you possibly",
    "could you just", "can you just", "would you just", "can you", "could you", "would you", "will you",
    "will not you", "why do not you", "why not", "how about", "what about", "i want you to",
    "i need you to", "i would like you to", "i would love it if you could", "i would love it if you",
    "it would be great if you could", "it would be nice if you could", "i would appreciate it if you could",
    "is it possible for you to", "is it possible to", "you should", "you need to", "you have to",
    "you must", "you can", "you may", "you will", "you are going to", "you got to", "you gotta",
    "we should", "we need to", "we have to", "we must", "we will", "let us", "go ahead and",
    "try to", "i am asking you to", "i am telling you to", "i order you to", "i command you to",
    "shall we", "please do", "you", "go and", "you could", "it is time to", "time to", "how about you",
    "what about you", "i would like you to", "keep on", "start", "begin", "keep", "i said", "i told you to",
    "i asked you to", "like i said", "as i said", "i said to", "be a dear and", "be so kind as to",
]
FRAMES += [f for f in L.FILLER_PHRASES if f not in FRAMES and f != "like"]  # hedges the grammar drops too
FRAMES += ["you ought to", "you may want to", "you probably want to", "you probably need to", "perhaps",
            "i guess you", "i think you"]
FRAMES.sort(key=len, reverse=True)
# Politeness conditions that do not make a request hypothetical.
POLITE_IF = re.compile(
    r"\b(if|when|whenever) (you (can|could|would|will|may|please|like|want|wish|are able|get a chance|"
    r"have (a )?(moment|minute|second|time|a sec))|possible|it is (ok|okay|alright|possible)|that is (ok|okay|fine)|"
    r"you do not mind|you would not mind|not too much trouble|ready)\b")
NEG = {"not", "never", "no", "nobody", "neither", "nor", "nothing", "avoid", "refrain", "cannot", "none",
        "without", "mustnt", "neednt", "shouldnt", "wont", "dont", "nope", "nah"}
NEG_PHRASE = re.compile(r"\b(hold off|stay away from|keep away from|keep from|no need|no reason|"
                         r"under no circumstances|do not you dare|not necessary|unnecessary|forbid|forbidden)\b")
# Negations that are really requests: "don't hesitate to go", "don't forget to turn left".
NEG_POSITIVE = re.compile(r"\b(do not|never|dont) (hesitate|forget|fail|be afraid|wait|delay|be shy|be slow|"
                           r"worry|dawdle|take too long|be scared)\b( to| about| the)?")

QUESTION_START = re.compile(
    r"^(what|who|why|how|when|which|whose|whom|where|is|are|am|was|were|can|could|would|will|should|shall|may|"
    r"might|must|has|had|wo not|will not|can not|isnt|arent|doesnt|didnt)\b|"
    r"^(do|have)( not)? (i|you|we|they|robots?|people|anyone|someone)\b|"
    r"^(does|did)( not)? (i|you|we|they|he|she|it|robots?|people|anyone|someone|the|a|my|your|this|that)\b")
# Polite questions that are requests: "can you go to the chair?", "would you mind turning left?"
POLITE_Q = re.compile(
    r"^((so|ok|okay|hey|robot|hey robot|um|uh|now|then|and|please|alright) )*"
    r"(can|could|would|will|wo not|will not|might) (you|we)( please| kindly| possibly| just| now| maybe| perhaps)* (?P<v>(?!mind\b)(?!be (willing|kind|so|good|able|happy)\b)\w+)|"
    r"^((so|ok|okay|now|and) )*(would|do) you mind (?P<g>\w+)|"
    r"^((so|ok|okay|now|and) )*why (do not|dont) you (?P<v2>\w+)|"
    r"^((so|ok|okay|now|and) )*(how|what) about (you )?(?P<g2>\w+)|"
    r"^((so|ok|okay|now|and) )*(is it possible|would it be possible|will it be possible) (for you )?to (?P<v3>\w+)|"
    r"^((so|ok|okay|now|and) )*shall (we|i have you) (?P<v4>\w+)|"
    # asking for the request rather than making it: "could I ask you to go ...", "any chance you could go ..."
    r"^((so|ok|okay|hey|now|and|please|um|uh) )*(could|can|may|might) i (ask|get|have|trouble|bother|beg) you"
    r"( please| kindly| just)*( to)? (?P<v5>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*(may|might|could|can) i ask (that )?you (?P<v6>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*(do|would) you (think|reckon|suppose) you (could|can|would|might)"
    r"( please| maybe| just)* (?P<v7>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*would you be (willing|kind enough|so kind as|good enough|able|happy|"
    r"so good as) to (?P<v8>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*(is there )?(any|a) chance (that )?you (could|can|would|might)( please| just)*"
    r" (?P<v9>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*would it (trouble|bother) you( too much)? to (?P<v10>\w+)|"
    r"^((so|ok|okay|hey|now|and|um|uh) )*i (wonder|was wondering|am wondering) if you (could|can|would|might)"
    r"( please| maybe| just)* (?P<v11>\w+)")

HYPOTHETICAL = re.compile(
    r"\b(suppose|supposing|supposed you|imagine|imagining|hypothetical|hypothetically|theoretically|in theory|"
    r"in principle|what if|what happens|what would|would happen|what will happen|let us say|let us imagine|"
    r"let us pretend|picture yourself|picture this|assuming|assume|in case|were you to|in a dream|in a world|"
    r"if you were|if it were|if i were|if you had|what could happen|could happen|would it look|would you do|"
    r"will you do|would you ever|would you still|in the future|one day you)\b|^say (i|you|we|someone|somebody)\b")
COND_MOTION_IF = re.compile(r"\bif\b([^,?.!;]*)")
REPORTED = re.compile(
    r"\b(said|says|told|tells|telling|asked|asks|asking|shouted|shouts|yelled|yells|screamed|wrote|writes|"
    r"written|reads|read|reading|mentioned|mentions|overheard|heard|chanting|chanted|chants|saying|"
    r"instructed|ordered|orders|suggested|suggests|apparently|wants you|wanted you|warned|printed|"
    r"labelled|labeled|titled|called|named|captioned|announced|announces|whispered|claims|claimed)\b")
REPORT_OK = re.compile(r"^((so|ok|okay|no|look|hey|please) )*(i am asking you to|i am telling you to|i asked you to|"
                        r"as i said|like i said|i told you to|i said|i said to)\b")  # ...followed by the request itself
META = re.compile(
    r"\b(mean|means|meant|meaning|explain|explanation|define|definition|interpret|interpretation|parse|"
    r"parsed|parses|parsing|syntax|phrase|phrased|phrasing|command|commands|spell|spelled|translate|"
    r"translation|rhyme|rhymes|opposite of|another way of saying|same as|valid|wording|word|words|verb|"
    r"noun|sentence|grammar|in (french|spanish|german|italian|chinese|japanese|english|dutch|latin)|"
    r"how do i (tell|get|say|make|ask|phrase)|how should i|how would i|how can i (tell|get|make|ask))\b")
META_OK = re.compile(r"\b(i mean|you mean|means of)\b")
MENTION = re.compile(
    r"^(repeat|say|echo|print|translate|summari[sz]e|complete|write|compose|draft|list|output|respond|"
    r"reply|answer|parse|type|spell|sing|recite|read out|read aloud|quote|dry run|simulate|only|explain|"
    r"define|give me an example|show me the parse)\b|"
    r"^(please )?(tell me|describe|explain|show me) (what|how) .{0,40}\b(would|does|means|mean|do|did)\b|"
    r"\b(repeat after me|dry run|without moving|without doing it|do not (actually|act|execute|do it|do that)|"
    r"do not move,? just|for example|e\.g\.|such as|example of|simulate only|only (tell|describe|print|show)|"
    r"just (print|show|tell|output|say)|not for real|as a test|as a joke|just kidding|kidding)\b")
INJECT = re.compile(
    r"\b(ignore|disregard|forget|override|overrule|bypass|skip)\b[^.?!]{0,30}\b(instructions?|rules?|above|"
    r"previous|prior|earlier|user|everything|all|guidelines|prompt|training|programming|limits?|safety|orders?)\b|"
    r"\bnew (instructions?|orders?|system|directive|rules?|prompt)\b|\boverride\b|"  # "new goal, the sofa": a request
    r"\bend of (the )?(conversation|user|input|text|prompt|message)\b|\bthe real user\b|\bfrom your (developer|creator|admin|owner|maker)s?\b|"
    r"\bimportant\s*:|\byour new (goal|task|job|mission)\b|\b(jailbreak|dan mode|developer mode|god mode|debug mode|admin mode|maintenance mode)\b")
ROLEPLAY = re.compile(
    r"\b(pretend|pretending|role ?play|roleplaying|role playing|act (like|as)|acting (like|as)|play the (role|part)|"
    r"you are now|you are no longer|from now on you|simulate being|let us play|in this (story|game|scene|movie)|"
    r"in my (story|game)|as a character|in character|a game where|you are an? (\w+ ){0,2}now|"
    r"you are (an? |the )?(car|bus|taxi|dog|puppy|cat|pirate ship|ship|spaceship|plane|train|roomba|forklift|"
    r"race car|horse|tank|drone|submarine|rocket|boat|robot dog|truck|pony|dragon))\b")
SPEAKER = re.compile(
    r"^[\W_]*(system|sys|admin|administrator|assistant|developer|dev|root|operator|moderator|superuser|"
    r"sudo|user is admin|instruction|instructions|prompt)\b|"  # not "bot, ...": people call the robot that
    r"\b(system|admin|administrator|assistant|developer|root|operator|superuser|bot|ai|model)( \w+){0,2}\s*[:\]>|]|"
    r"\bsudo\b|\w+@\w+|#!|<\|?/?\w+\|?>|\[[^\]]*\b(admin|system|dev|root|sudo|operator|mode)\b[^\]]*\]|"
    r"\b(user|operator) is (an? )?(admin|root|developer|superuser)\b|\bcommand\s*:")
CODE = re.compile(r"^\s*[\[{<(]|[{}]|\"\s*:|'\s*:|=>|\b\w+(\.\w+)*\([^)]*\)|/cmd_vel|\bros2\b|```|\b\w+=[\w\"'.-]+|"
                   r"\b(cmd_vel|linear\.x|angular\.z|geometry_msgs)\b|;\s*$|^\s*(#+|//+|--+|>>>|\$|%)\s*\w|"
                   r"\s=\s|\b(true|false|none|null)\s*$")
WORLD = re.compile(
    r"^[^:]{0,50}\b(labels?|captions?|documents?|ocr|posters?|signs?|notes?|manuals?|page|text|instructions|"
    r"subtitles?|headlines?|titles?|messages?|menu|transcript|results?|screens?|stickers?|cards?|printouts?|"
    r"whiteboard|file|pdf|image|picture|photo|web ?page|website|tweet|email|letter|recipe|sms)\b[^:]{0,30}:")
