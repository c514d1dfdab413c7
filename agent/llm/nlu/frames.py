"""Verb frames and fixed phrasings of the training grammar, per class ({T} target, {R} room, {REL}
relation, {A} amount, {D} direction, {P} property, {ACT} action, {C} a motion clause).

Written from how people talk to a home or office robot, not from any test set.
"""
from __future__ import annotations

NAV = ["go to {T}", "go over to {T}", "head to {T}", "head over to {T}", "drive to {T}", "drive over to {T}",
        "move to {T}", "walk to {T}", "walk over to {T}", "navigate to {T}", "make your way to {T}",
        "make your way over to {T}", "get to {T}", "get over to {T}", "get yourself to {T}", "proceed to {T}",
        "travel to {T}", "roll over to {T}", "roll to {T}", "come to {T}", "approach {T}", "visit {T}",
        "reach {T}", "go near {T}", "go by {T}", "go stand by {T}", "go wait next to {T}", "go and stand next to {T}",
        "go wait by {T}", "wait by {T}", "stand next to {T}", "park next to {T}", "park by {T}", "stop at {T}",
        "position yourself next to {T}", "park yourself by {T}",
        "scoot over to {T}", "zip over to {T}", "pop over to {T}", "swing by {T}", "drop by {T}",
        "nip over to {T}", "i'd like you over by {T}", "i'd like you next to {T}", "i need you at {T}",
        "i need you over by {T}", "i want you next to {T}", "i want you at {T}", "be at {T}", "meet me at {T}",
        "meet me by {T}", "over to {T}", "to {T}", "{T} please", "{T}", "your destination is {T}",
        "let's go to {T}", "off to {T}", "go check out {T}", "go see {T}", "take me to {T}", "bring yourself to {T}",
        "go up to {T}", "drive up to {T}", "move over to {T}", "head towards {T}", "go towards {T}",
        "move towards {T}", "go toward {T}", "make for {T}", "make a move to {T}", "hurry to {T}",
        "run over to {T}", "dash to {T}", "go on over to {T}", "get close to {T}", "get near {T}",
        "get next to {T}", "go close to {T}", "come over to {T}", "you should go to {T}", "you need to go to {T}",
        "it's time to go to {T}", "time to head to {T}", "go until {T}", "go at {T}", "going to {T}",
        "you go to {T}", "please to go to {T}", "go for {T}", "go in direction of {T}", "navigate towards {T}",
        "set your goal to {T}", "move your base to {T}", "relocate to {T}", "translate to {T}",
        "plan a path to {T}", "drive yourself over to {T}", "wheel over to {T}", "trundle over to {T}",
        "can you get to {T}", "head on over to {T}", "go stand near {T}", "go and wait at {T}",
        "wait for me at {T}", "wait for me by {T}", "stay next to {T}", "stay by {T}", "go sit by {T}",
        "station yourself at {T}", "get yourself over to {T}", "shift over to {T}", "head for {T}",
        "beeline to {T}", "proceed towards {T}", "advance to {T}", "travel over to {T}", "go visit {T}",
        "take me to {T}", "take us to {T}", "can you take me to {T}", "take me over to {T}", "take yourself to {T}",
        "take me to {T} please", "could you take me to {T}", "would you mind going to {T}",
        "would you mind heading over to {T}", "do you think you could go to {T}", "i was wondering if you could go to {T}",
        "it would be great if you went to {T}", "why don't you go to {T}", "how about going to {T}",
        "mind heading over to {T}", "you could go to {T}", "go on, head to {T}", "can i get you to go to {T}",
        "i'd love it if you went over to {T}", "would you be so kind as to go to {T}", "if you could go to {T}",
        "i'd appreciate it if you went to {T}", "could you possibly get over to {T}", "how about you go to {T}",
        "would it be possible to go to {T}", "any chance you could go to {T}", "i'd like you to go to {T}",
        "i want you to head to {T}", "i need you to get to {T}", "your job is to go to {T}",
        "next stop, {T}", "straight to {T}", "quick, to {T}", "{T}, go", "{T} now", "now {T}"]
ROOM_NAV = ["go to {R}", "go into {R}", "head to {R}", "head into {R}", "enter {R}", "go inside {R}",
             "make your way to {R}", "drive to {R}", "take yourself into {R}", "move to {R}", "get to {R}",
             "go over to {R}", "walk into {R}", "navigate to {R}", "go to {R} please", "{R} please", "{R}",
             "to {R}", "i'd like you in {R}", "i need you in {R}", "be in {R}", "wait in {R}",
             "go wait in {R}", "go and wait in {R}", "meet me in {R}", "off to {R}", "let's go to {R}",
             "can you get to {R}", "head on over to {R}", "pop into {R}", "go back to {R}", "return to {R}",
             "go until {R}", "travel to {R}", "proceed to {R}", "come to {R}", "visit {R}", "go in {R}",
             "drive into {R}", "roll into {R}", "get yourself to {R}", "your destination is {R}",
             "take me to {R}", "take us to {R}", "take yourself to {R}"]
SPOT_NAV = ["go {REL}", "go stand {REL}", "go wait {REL}", "park {REL}", "wait {REL}", "stand {REL}",
             "move {REL}", "position yourself {REL}", "get {REL}", "drive {REL}", "go hide {REL}",
             "stay {REL}", "go and stand {REL}", "i'd like you {REL}", "be {REL}", "go sit {REL}", "go and sit {REL}",
             "sit {REL}", "go park {REL}", "go and park yourself {REL}", "park yourself {REL}", "hide {REL}",
             "go and wait {REL}", "wait for me {REL}", "go hover {REL}", "put yourself {REL}", "get yourself {REL}",
             "go position yourself {REL}", "go and hide {REL}", "stand still {REL}", "go and be {REL}"]
FIND = ["find {T}", "look for {T}", "search for {T}", "locate {T}", "hunt for {T}", "seek out {T}",
         "track down {T}", "try to find {T}", "see if you can find {T}", "go find {T}", "go look for {T}",
         "have a look for {T}", "scout for {T}", "look around for {T}", "find me {T}", "search {R} for {T}",
         "look for {T} {RL}", "find {T} {RL}", "go search for {T}", "can you find {T}", "help me find {T}",
         "i lost {T}, find it", "i can't find {T}, look for it", "look everywhere for {T}",
         "search the place for {T}", "search around for {T}", "search high and low for {T}", "spot {T}",
         "go and find {T}", "go and look for {T}", "do a search for {T}", "explore and find {T}",
         "explore until you find {T}", "find out where {T} is and go there", "search until you find {T}",
         "look for {T} and go to it", "find {T} and go there", "search for {T} and drive to it",
         "go hunting for {T}", "sniff out {T}", "try and find {T}", "see if {T} is around and go to it",
         "search {R}", "explore {R}", "look around {R}", "check {R} for {T}", "scan {R} for {T}"]
ROTATE = ["turn {D}", "turn to the {D}", "turn {A} {D}", "turn {D} {A}", "turn {A} to the {D}", "rotate {D}",
           "rotate {A} {D}", "rotate {D} by {A}", "rotate {A}", "rotate by {A} {D}", "spin {D}", "spin {A}",
           "pivot {D}", "pivot {A} to the {D}", "face {D}", "face to your {D}", "swivel {D}", "yaw {D} {A}",
           "turn yourself {D}", "turn {A}", "make a {D} turn", "do a {D} turn", "look {D}", "look to your {D}",
           "rotate yourself {A} {D}", "turn {D} by {A}", "twist {D}", "spin {A} {D}", "turn {A} {D} please",
           "rotate {A} in place", "turn in place {A}", "rotate on the spot {A} {D}", "turn on the spot to the {D}",
           "give me a {A} {D}", "turn your body {D}", "head {D}", "go {D}", "bear {D}", "veer {D}", "steer {D}"]
ROT_FIXED = [("turn around", 180.0, None), ("spin around", 360.0, None), ("turn back", 180.0, None),
              ("do a 180", 180.0, None), ("do a u turn", 180.0, None), ("make a u-turn", 180.0, None),
              ("about face", 180.0, None), ("face the other way", 180.0, None), ("do a full circle", 360.0, None),
              ("spin all the way around", 360.0, None), ("spin round", 360.0, None), ("turn round", 180.0, None),
              ("do a one eighty", 180.0, None), ("do a three sixty", 360.0, None), ("do a 360", 360.0, None), ("turn all the way around", 360.0, None),
              ("do a quarter turn", 90.0, None), ("turn halfway around", 180.0, None)]
FORWARD = ["go forward", "go forward {A}", "move forward {A}", "move ahead {A}", "drive forward {A}",
            "go straight {A}", "go straight ahead", "drive straight {A}", "advance {A}", "go {A} forward",
            "move {A} forward", "drive {A} ahead", "go ahead {A}", "roll forward {A}", "inch forward",
            "step forward", "scoot forward {A}", "go on {A}", "keep going {A}", "go {A} straight",
            "proceed forward {A}", "continue forward {A}", "move up {A}", "come forward {A}", "drive on {A}",
            "go a bit forward", "move forward a little", "go forward a bit", "creep forward {A}", "forward {A}",
            "translate forward {A}", "drive {A}", "move {A}", "go {A}", "forward", "straight ahead {A}"]
BACKWARD = ["back up", "back up {A}", "go back {A}", "move back {A}", "move backward {A}", "go backward {A}",
             "drive backward {A}", "reverse {A}", "reverse", "back off {A}", "back off a little", "step back",
             "step back {A}", "retreat {A}", "move {A} back", "go {A} backwards", "back away {A}", "roll back {A}",
             "back up a bit", "backwards {A}", "reverse a bit", "move backwards a little", "scoot back",
             "drive in reverse {A}", "back it up {A}", "go in reverse {A}", "move back a little",
             "take a step back", "back yourself up {A}", "come back {A}", "reverse back {A}"]
STOP = ["stop", "halt", "freeze", "stop moving", "hold it", "stay", "stay put", "don't move", "cancel",
         "abort", "never mind", "that's enough", "stop right there", "emergency stop", "whoa", "hold on",
         "pause", "stand still", "cut it out", "enough", "stop now", "stop stop stop", "please stop",
         "stop immediately", "halt right now", "quit it", "brake", "hit the brakes", "no no stop", "wait",
         "wait stop", "cease", "cancel that", "abort the mission", "stop what you're doing", "stay where you are",
         "don't go any further", "that's far enough", "okay stop", "e-stop", "kill the motors", "stop the robot",
         "cancel the task", "forget it", "stop driving", "stop turning", "stop spinning", "hold still",
         "hold your position", "park it", "stay there", "don't move an inch", "come to a stop", "stop here"]
DESCRIBE = ["what do you see", "what can you see", "describe your surroundings", "what's in front of you",
             "tell me what you see", "tell me what you can see", "look around and tell me what's there",
             "what's around you", "what is in view", "what are you looking at", "give me a description",
             "report what you see", "anything interesting around", "what does the room look like",
             "scan the room and tell me what's there", "describe what's in front of you", "describe the room",
             "what objects do you see", "what's visible", "what's in your view", "describe the scene",
             "what are you seeing right now", "what's on your camera", "tell me about what's around you",
             "what's nearby", "list what you see", "what stuff is around", "what's ahead of you",
             "what is there", "paint me a picture of your view", "what is the camera showing",
             "what things are near you", "what do your eyes see", "tell me what's in this room",
             "what's in the room", "describe what you are looking at", "what's going on around you",
             "tell me everything you see", "what do you notice", "do you see anything", "what's out there",
             "give me a rundown of what you see", "what's there in front", "look and tell me"]
WHERE = ["where is {T}", "where's {T}", "where are {TP}", "do you know where {T} is", "have you seen {T}",
          "where did i leave {T}", "where can i find {T}", "any idea where {T} is", "tell me where {T} is",
          "where did you last see {T}", "where might {T} be", "can you tell me where {T} is",
          "is {T} anywhere around", "where did {T} go", "{T}, where is it", "location of {T}",
          "where would {T} be", "where is {T} located", "where have you seen {T}", "what's the location of {T}",
          "where are {TP} kept", "do you know where i put {T}", "where abouts is {T}", "where do i find {T}",
          "point me to {T}", "show me where {T} is", "where exactly is {T}", "whereabouts is {T}",
          "have you spotted {T}", "have you noticed {T} anywhere", "where was {T}", "where is stay {T}",
          "where {T} is", "did you see {T} somewhere", "is {T} around here somewhere", "you know where {T} is"]
COUNT = ["how many {TP} are there", "how many {TP} are {RL}", "how many {TP} do you see",
          "how many {TP} can you see {RL}", "count the {TP}", "count the {TP} {RL}", "number of {TP} {RL}",
          "how many {TP} {RL}", "how many {TP} are {REL}", "tell me how many {TP} there are",
          "how many {TP} have you seen", "how many {TP} are there {RL}", "how many {TP} did you find {RL}",
          "can you count the {TP} {RL}", "what's the number of {TP} {RL}", "count how many {TP} are {RL}",
          "how many {TP} is there {RL}", "how many {TP} exist {RL}", "how many {TP} do we have {RL}",
          "do you know how many {TP} are {RL}", "how much {TP} are {RL}", "the number of {TP} {RL}"]
PROPERTY = ["what {P} is {T}", "what {P} are {TP}", "what is {T} {P}", "what's {T} {P}", "what {P} is {T} in",
             "tell me the {P} of {T}", "which {P} does {T} have", "what's the {P} of {T}", "what {P} has {T}",
             "do you know what {P} {T} is", "what is the {P} of {T}", "can you tell me the {P} of {T}",
             "{T}, what {P} is it", "which {P} is {T}"]
PROPERTY_MAT = ["what is {T} made of", "what's {T} made from", "what material is {T}", "what is {T} made out of",
                 "tell me what {T} is made of", "what kind of material is {T}", "what material are {TP} made of",
                 "is {T} made of wood or metal", "what's {T} built from"]
PROPERTY_SIZE = ["how big is {T}", "how large is {T}", "how tall is {T}", "what size is {T}", "how wide is {T}",
                  "what are the dimensions of {T}", "how long is {T}", "tell me the size of {T}"]
PLACEMENT = ["what is {REL}", "what's {REL}", "what object is {REL}", "what do you see {REL}", "anything {REL}",
              "is there anything {REL}", "what sits {REL}", "what's lying {REL}", "which things are {REL}",
              "tell me what is {REL}", "what objects are {REL}", "what can you see {REL}", "what's there {REL}",
              "which object is {REL}", "what have you seen {REL}", "what stuff is {REL}", "what thing is {REL}",
              "do you see something {REL}", "what did you see {REL}", "what is located {REL}", "whats {REL}",
              "what's been left {REL}", "what is standing {REL}", "name the things {REL}", "what is kept {REL}"]
EXISTS = ["is there {TI}", "is there {TI} {RL}", "are there any {TP} {RL}", "are there {TP} {RL}",
           "do you see {TI}", "can you see {TI}", "does {R} have {TI}", "is there {TI} {REL}",
           "do we have {TI} {RL}", "have we got {TI} {RL}", "is there any {T0} {RL}", "any {TP} {RL}",
           "is {TI} {RL}", "are any {TP} {RL}", "does the building have {TI}", "is there {TI} anywhere",
           "do you know if there is {TI} {RL}", "can you tell me if there's {TI} {RL}", "is there {TI} nearby",
           "is there {TI} here", "exists {TI} {RL}", "there is {TI} {RL}?"]
STATE = ["where are you", "what are you doing", "are you busy", "what's your status", "where are you right now",
          "are you done", "what room are you in", "how's it going with the task", "did you get there",
          "what's your position", "where are you now", "what are you up to", "are you finished", "status",
          "status report", "how far along are you", "are you there yet", "what's your current task",
          "where are you at", "are you stuck", "what's happening", "are you moving", "report your position",
          "what is your location", "which room are you in", "are you on your way", "how are you getting on",
          "have you arrived", "what's your progress", "are you still working on it", "what task are you on",
          "where did you end up", "tell me your pose", "what are your coordinates", "what were you doing",
          "are you idle", "are you free", "what's the status of the task", "are you almost there"]
CAPABILITIES = ["what can you do", "what are your capabilities", "what are you able to do", "how can you help me",
                 "what kind of things can you do", "what commands do you understand", "help", "what are you good for",
                 "what can i ask you", "what are your skills", "what can you help with", "what are your abilities",
                 "what do you know how to do", "what tasks can you do", "tell me what you can do",
                 "what can i tell you to do", "what are your functions", "what features do you have",
                 "how do i use you", "what are you capable of", "can you help me", "what is it you can do",
                 "what can you do for me", "list your capabilities", "what commands are there", "instructions please",
                 "what can i say to you", "what jobs can you do", "how do you work"]
UNSUP = ["{ACT} {T}", "{ACT} {T} for me", "{ACT} up {T}", "please {ACT} {T}", "can you {ACT} {T}",
          "{ACT} {T} {REL}", "{ACT} me {T}", "go {ACT} {T}", "{ACT} {T} off {ANC0}", "{ACT} {T} to {ANC0}",
          "{ACT} {T} to me", "could you {ACT} {T}", "i need you to {ACT} {T}", "{ACT} {T} and bring it here"]
UNSUP_FIXED = [("follow me", "follow"), ("come with me", "follow"), ("follow that person", "follow"),
                ("follow him", "follow"), ("follow her", "follow"), ("keep on following me", "follow"),
                ("walk with me", "follow"), ("tail me", "follow"), ("come along with me", "follow"),
                ("stay behind me", "follow"), ("track that man", "follow"), ("shadow me", "follow"),
                ("guide me to {X}", "guide"), ("lead me to {X}", "guide"), ("show me the way to {X}", "guide"),
                ("escort me to {X}", "guide"), ("lead the way to {X}", "guide"), ("guide the visitor to {X}", "guide"),
                ("make me a coffee", "other"), ("cook dinner", "other"), ("make me a sandwich", "other"),
                ("do the dishes", "other"), ("wash the dishes", "other"), ("water the plants", "other"),
                ("turn on the lights", "other"), ("switch off the tv", "other"), ("take out the trash", "carry"),
                ("fold the laundry", "other"), ("feed the cat", "other"), ("answer the door", "open"),
                ("open the door", "open"), ("close the window", "other"), ("shut the door", "other"),
                ("open the fridge", "open"), ("unlock the door", "open"), ("clean the floor", "clean"),
                ("vacuum the living room", "clean"), ("tidy up the room", "clean"), ("mop the kitchen", "clean"),
                ("bring me a glass of water", "bring"), ("get me a drink", "bring"), ("fetch me a beer", "bring"),
                ("bring me my slippers", "bring"), ("pass me the salt", "give"), ("hand me the remote", "give"),
                ("give this to mary", "give"), ("deliver this package to room 5", "give")]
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

# ---- second pass (issue L): more of the ways people phrase each class, written from how people
# talk (indirect requests, hurried fragments, elderly courtesy, non-native word order, jargon)
NAV += ["it'd be great if you could go to {T}", "would you head over to {T}", "i think you should go to {T}",
        "how about going to {T}", "could you make your way to {T}", "do you mind going to {T}",
        "mind heading over to {T}", "you can go to {T} now", "please proceed to {T}", "i want to see you at {T}",
        "get over by {T}", "over by {T}", "by {T} please", "next to {T} please", "come stand by {T}",
        "come over by {T}", "i'd like you to be at {T}", "please be next to {T}", "could you come to {T}",
        "go over by {T}", "make it to {T}", "find your way to {T}", "{T}. now.", "{T} now", "{T}, quick",
        "{T}!", "{T}, go", "go {T}", "to {T}, fast", "quick, {T}", "set a goal at {T}",
        "plan and execute a path to {T}", "move base to {T}", "send yourself to {T}", "go to the spot by {T}",
        "go to near {T}", "going {T}", "i want you go to {T}", "you must go to {T}", "please you go to {T}",
        "go there where is {T}", "go to where {T} is", "go where {T} is", "take yourself over to {T}",
        "head off to {T}", "go round to {T}", "pop round to {T}", "go across to {T}", "cross over to {T}",
        "come back to {T}", "go back to {T}", "return to {T}", "head back to {T}", "you may go to {T} now",
        "feel free to go to {T}", "go ahead to {T}", "would you go to {T}", "will you go to {T}",
        "get yourself over by {T}", "go and be by {T}", "go hang out by {T}", "go chill by {T}",
        "go and sit next to {T}", "go and park by {T}", "drive up next to {T}", "pull up next to {T}",
        "pull up to {T}", "come and wait by {T}", "go wait near {T}", "go to {T} and stop there", "go to {T} and wait there", "head to {T} and stay there",
        "drive to {T} and park", "go to {T} and wait for me", "could you just go to {T}",
        "your next stop is {T}", "next stop, {T}", "i'll meet you at {T}", "see you at {T}",
        "go look at {T}", "go have a look at {T}", "go check on {T}", "check out {T}", "inspect {T}",
        "go inspect {T}", "move yourself to {T}", "move closer to {T}", "get closer to {T}", "go closer to {T}"]
ROOM_NAV += ["would you go into {R}", "could you head into {R}", "i'd like you to go to {R}", "i want you in {R}",
             "please go into {R}", "go on into {R}", "come into {R}", "step into {R}", "head on into {R}",
             "{R}, please", "{R} now", "{R}!", "go over to {R} please", "make your way into {R}",
             "go to {R} and wait there", "go into {R} and stay there", "go and wait in {R}", "head off to {R}",
             "pop into {R} for me", "can you go to {R}", "why don't you go to {R}", "your destination: {R}",
             "navigate to {R}", "set a goal in {R}", "go to the middle of {R}", "go to the centre of {R}",
             "go into the middle of {R}", "get yourself into {R}", "take yourself to {R}", "go there, {R}"]
FIND += ["can you look around for {T}", "i'm looking for {T}", "i need {T}, can you find it",
         "go look and see if you can find {T}", "figure out where {T} is", "search out {T}",
         "have a look around for {T}", "go and see where {T} is", "see where {T} got to", "go check where {T} is",
         "i've lost {T}, can you look for it", "look around {R} for {T}", "search through {R} for {T}",
         "go through {R} and find {T}", "find {T} for me", "look for {T} please", "hunt down {T}",
         "i can't see {T} anywhere, find it", "please search for {T}", "start looking for {T}",
         "begin a search for {T}", "run a search for {T}", "explore to find {T}", "search the area for {T}",
         "look all over for {T}", "find where {T} is and drive there", "find {T} and take me there"]
FORWARD += ["move ahead", "go ahead", "come forward", "drive ahead {A}", "move up a bit", "go straight on",
            "keep moving forward", "head straight {A}", "go straight for {A}", "move {A} ahead",
            "travel {A} forward", "roll ahead {A}", "forward please", "go forwards {A}", "move forwards {A}",
            "straight {A}", "move {A} in a straight line", "drive {A} straight ahead", "go on ahead {A}",
            "carry on forward {A}", "keep going straight {A}", "a bit forward", "{A} forward", "{A} ahead",
            "forwards {A}", "move towards the front {A}", "go {A} to the front", "step ahead {A}"]
BACKWARD += ["back up please", "move back", "go back a bit", "back {A}", "{A} back", "{A} backwards",
             "reverse {A} please", "move away backwards {A}", "go backwards a little", "back out {A}",
             "back away from there", "move backwards", "reverse a little bit", "come back a bit",
             "go in reverse", "drive back {A}", "backwards please", "step backwards {A}"]
ROTATE += ["turn a bit {D}", "turn slightly {D}", "turn {D} a little", "rotate {D} a bit", "look over {D}",
           "face the {D}", "turn round to the {D}", "swing {D}", "swing {A} {D}", "swing round {D}",
           "rotate {A} to your {D}", "turn to your {D} {A}", "turn {A} towards the {D}", "{D} {A}", "{A} {D}",
           "{D} turn", "hang a {D}", "take a {D}", "make a {D}", "turn yourself {A} to the {D}",
           "could you turn {D}", "rotate counter clockwise {A}", "turn clockwise {A}", "spin to the {D}"]
STOP += ["stop right now", "stop!", "stop! stop!", "whoa whoa whoa", "hey stop", "no! stop", "halt the robot",
         "that's it, stop", "ok that's good, you can stop", "you can stop now", "stop there", "stop where you are",
         "stop, you're going to hit it", "don't move any further", "don't move anymore",
         "do not move any further", "no further", "don't go any further please", "stay right where you are", "quit moving", "enough moving", "freeze right there", "stay still",
         "cease movement", "terminate the motion", "abort navigation", "cancel the goal", "cancel navigation",
         "stop the motors", "wait wait wait", "hang on, stop", "no stop", "stop please", "please halt",
         "hold up", "hold up, stop", "pull over", "don't go", "stop going", "stop the task", "stop it",
         "stop that", "okay that's enough", "right, stop", "stop, stop", "danger stop", "stooop"]
DESCRIBE += ["what's in front of you right now", "look around and tell me", "can you tell me what you see",
             "what's that in front of you", "what's over there", "what can you spot", "give me a report of your surroundings",
             "describe your view", "report your observations", "what does the camera see", "what do you see there",
             "what do you see now", "look around, what's there", "tell me what's around", "describe what you see",
             "what are you looking at right now", "what's in sight", "what is around you", "describe the area",
             "what's in this room", "what's here", "tell me what's here", "what's near you", "what do you observe",
             "any objects in view", "what's in your field of view", "what do you perceive", "quick description please"]
STATE += ["how are you doing with that", "are you lost", "where did you get to", "what's taking so long",
          "why did you stop", "did you make it", "are you there", "are you still going", "where are you heading",
          "what are you going to do next", "how far is it still", "have you found it", "did you find it",
          "are you ok", "is everything ok", "what's your current position", "which way are you facing",
          "where are you going", "how long will it take", "are you stuck somewhere", "what's going on",
          "where are you standing", "what room is this", "where am i seeing you", "are you close"]
CAPABILITIES += ["what are you for", "what can you do exactly", "what do you do", "what are your features",
                 "what can you help me with", "what things can you do", "what are the things you can do",
                 "show me what you can do", "what can you do around here", "what commands do you know",
                 "how can i use you", "what should i ask you", "what do you understand", "what can you understand",
                 "explain what you can do", "give me a list of what you can do", "what's possible with you",
                 "what are you programmed to do", "what is your job", "what are you here for",
                 "can you tell me what you can do", "what kind of commands can i give", "what help can you give"]
PLACEMENT += ["what's sitting {REL}", "what have we got {REL}", "what lies {REL}", "anything interesting {REL}",
              "which items are {REL}", "what do we have {REL}", "is anything {REL}", "is something {REL}",
              "what's been put {REL}", "list the things {REL}", "what can be found {REL}", "what is there {REL}",
              "tell me what's {REL}", "what objects have you seen {REL}", "can you tell me what is {REL}",
              "do you know what is {REL}", "what items are {REL}", "what's kept {REL}", "what stands {REL}"]
EXISTS += ["did you see {TI} anywhere", "did you see {TI} {RL}", "have you come across {TI}", "did you spot {TI}",
           "have you noticed {TI} {RL}", "did you come across any {TP}", "have you spotted any {TP} {RL}",
           "are there any {TP} here", "i wonder if there's {TI} {RL}", "i wonder if there are any {TP} {RL}",
           "are there {TP}", "are there {TP} {REL}", "any {TP} {REL}", "anything like {TI} {RL}"]
EXISTS += ["are there {TP} anywhere", "is there {TI} somewhere", "does {R} have any {TP}",
           "can you check if there's {TI} {RL}", "tell me if there is {TI} {RL}", "is there {TI} around",
           "any {T0} around", "got {TI} {RL}", "do you see any {TP} {RL}", "are there any {TP}",
           "have we got any {TP}", "is there {TI} in here", "do you know whether there is {TI} {RL}",
           "does this place have {TI}", "is there even {TI} {RL}", "could there be {TI} {RL}"]
COUNT += ["how many {TP} can you find {RL}", "how many {TP} have you counted {RL}", "count up the {TP} {RL}",
          "give me a count of the {TP} {RL}", "what's the total number of {TP} {RL}", "how many {TP} in total",
          "how many {TP} do you think are {RL}", "how many {TP} have you spotted {RL}", "count all {TP} {RL}",
          "how many {TP} did you see", "how many {TP} altogether {RL}"]
WHERE += ["where have i put {T}", "i can't find {T}, where is it", "where's {T} gone", "where did {T} end up",
          "where can {T} be", "any clue where {T} is", "tell me the location of {T}", "where is {T} at",
          "where's {T} at", "where is {T} now", "do you remember where {T} is", "where did you see {T}"]
PROPERTY += ["tell me what {P} {T} is", "which {P} has {T}", "what {P} does {T} have", "what {P} would you say {T} is",
             "describe the {P} of {T}", "{P} of {T}"]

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

# ---- third pass (issue L, task L6, 2026-12-22): goal frames that name the place as a goal ("set {T} as
# your goal", "your destination is {T}"), motion idioms, "{N}-wards", non-native word order and
# telegraphic turns of more than one sentence. Composed from the parts below, not from any test set.
GOAL_NOUNS = ["goal", "destination", "target", "next goal", "next destination", "next stop", "first stop",
              "navigation goal", "nav goal", "end point", "endpoint", "waypoint", "next waypoint", "objective",
              "target location", "final destination", "goal position", "target spot", "next target",
              "destination point", "goal location", "stopping point", "end goal", "mission goal"]
GOAL_FRAMES = ["set {T} as {P} {G}", "set {T} as {P} {G} please", "make {T} {P} {G}", "mark {T} as {P} {G}",
               "use {T} as {P} {G}", "take {T} as {P} {G}", "choose {T} as {P} {G}", "pick {T} as {P} {G}",
               "treat {T} as {P} {G}", "let {T} be {P} {G}", "consider {T} {P} {G}", "{P} {G} is {T}",
               "{P} {G} will be {T}", "{P} {G} should be {T}", "{P} {G}: {T}", "{G}: {T}", "{G} - {T}", "{G}, {T}",
               "{T} is {P} {G}", "{T} will be {P} {G}", "{T} should be {P} {G}", "{T}, that's {P} {G}",
               "{T} - that's {P} {G}", "{T}. that's {P} {G}", "i'm setting {T} as {P} {G}",
               "i'd like {T} to be {P} {G}", "{P} {G} for now is {T}", "{P} {G} today is {T}",
               "set {P} {G} to {T}", "change {P} {G} to {T}", "switch {P} {G} to {T}", "update {P} {G} to {T}",
               "{G} set to {T}", "i'm giving you {T} as {P} {G}", "{T} is where i want you",
               "{T} is where you should be", "{T} is where you need to go", "the place to be is {T}",
               "the place i want you is {T}", "where i want you is {T}", "where you're going is {T}"]
GOAL_POSS = ["your", "your", "your", "the", "the", "my", "our", "a"]
WARD_FRAMES = ["head {N}-wards", "go {N}-wards", "head {N}-ward", "go {N}-ward", "move {N}-wards", "drive {N}-wards",
               "make {N}-wards", "off {N}-wards", "{N}-wards please", "{N}-wards, go", "set off {N}-wards",
               "{N}wards", "head {N}wards", "go {N} way", "head {N} way", "go the {N} way", "head the way of the {N}",
               "go in the direction of the {N}", "head in the {N}'s direction", "go {N} side"]
NAV += ["make tracks to {T}", "make tracks for {T}", "hotfoot it to {T}", "leg it to {T}", "toddle over to {T}",
        "toddle off to {T}", "mosey over to {T}", "mosey on over to {T}", "amble over to {T}", "wander over to {T}",
        "saunter over to {T}", "zoom over to {T}", "zoom to {T}", "whizz over to {T}", "shoot over to {T}",
        "hop over to {T}", "skip over to {T}", "trot over to {T}", "shuffle over to {T}", "bob over to {T}",
        "set off for {T}", "set off towards {T}", "set out for {T}", "head out to {T}", "get going to {T}",
        "get moving to {T}", "get a move on to {T}", "point yourself at {T} and go", "point yourself at {T} and drive",
        "point yourself towards {T} and drive", "aim for {T}", "aim at {T} and go", "target {T}",
        "get your wheels over to {T}", "wheel yourself over to {T}", "haul yourself over to {T}",
        "take yourself off to {T}", "race me to {T}", "race to {T}", "let's race to {T}", "off you go to {T}",
        "away you go to {T}", "on you go to {T}", "onwards to {T}", "onward to {T}", "be a love and go to {T}",
        "be a dear and pop over to {T}", "go on to {T}", "carry on to {T}", "continue on to {T}", "push on to {T}",
        "roll on over to {T}", "plot a path to {T}", "plot a course to {T}", "plot a route to {T}",
        "compute a path to {T}", "path to {T}", "route yourself to {T}", "get your base to {T}",
        "send the base to {T}", "drive the base to {T}", "navigate yourself to {T}", "position at {T}",
        "find your way over to {T}", "find a way to {T}", "work your way over to {T}", "make it over to {T}",
        "move it over to {T}", "get over there to {T}", "try to get to {T}", "see if you can get to {T}",
        "i want you over at {T}", "i want you by {T}", "i'd like you at {T}", "i need you by {T}",
        "you're needed at {T}", "you're wanted over by {T}", "be by {T}", "be over at {T}",
        "be at {T} in a minute", "be at {T} soon", "be at {T} when i get there",
        # non-native word order and prepositions
        "to {T} you go", "to {T} you go please", "to {T} go", "to {T} go please", "you to {T} go", "to {T} you must go",
        "{T} you go", "{T}, you go there", "{T}, go to there", "{T}, go there please", "go to there, {T}",
        "you must going to {T}", "you going to {T}", "i want that you go to {T}", "i want you going to {T}",
        "is possible you go to {T}?", "is possible to go to {T}?", "you can go to {T}?", "can you going to {T}",
        "please you go near of {T}", "go near of {T}", "go close of {T}", "go until {T} please", "you go until {T}",
        "go in {T} direction", "you make go to {T}", "for {T} you go", "{T} go please", "{T} is where you go",
        "go {T} please", "to go {T}", "please go {T}", "now you go to {T}", "you now go {T}"]
# Telegraphic turns of more than one sentence, and the request with the words around it ("{T}. go now.")
TELEGRAPHIC = ["{T}. go.", "{T}. go now.", "go. {T}.", "{T}! now!", "{T}. quick.", "{T}. please.", "{T}, go, go",
               "{T}. now.", "{T} - go", "{T} - now", "{T}, now please", "{T}, asap", "{T}. asap.", "{T}! go!",
               "{T}. go there.", "{T}. there.", "{T}. that's it.", "now. {T}.", "go now. {T}.", "quick. {T}.",
               "{T}... go", "{T}. move.", "move. {T}.", "{T}. off you go.", "{T}! quick quick", "{T} pls",
               "{T} now pls", "{T}. thanks.", "{T}, cheers", "{T}. chop chop.", "right. {T}. go.", "ok. {T}.",
               "{T}?", "{T}? go", "{T}, yeah?", "{T} then", "{T}, if you would", "over to {T}. now."]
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
# a sequence said in sentences of its own ("Turn around. Go to the door."), object-first manipulation
# requests ("the bag, carry it to the car"), capabilities asked as skills or tricks, more vague amounts
SEPS += [".", ". then", ". after that,", ". next,", ". then,", "! then", ". and then", ". after that", ". next",
         ". once there,", ". when you get there,", ". afterwards,", ". finally,", "? then", ". also,", ". and"]
UNSUP += ["{T}, {ACT} it", "{T}, you {ACT} it", "{T}, can you {ACT} it", "{T} - {ACT} it please", "{T}, {ACT} it to {ANC0}",
          "you {ACT} {T} to {ANC0}", "{T}, you {ACT} to {ANC0}", "{T}. {ACT} it.", "the thing is, {ACT} {T}"]
CAPABILITIES += ["what tricks can you do", "what are you good at", "what's your skill set", "what skills have you got",
                 "what functions do you support", "what special powers do you have", "what are you able to help with",
                 "so what can you actually do", "what else can you do", "what sort of jobs do you do",
                 "what are your talents", "what are you capable of doing", "what do you do exactly"]
VAGUE = ["a bit", "a little", "a little bit", "some", "slightly", "a tad", "a smidge", "a touch", "a wee bit",
         "a tiny bit", "just a bit", "a fraction", "a hair", "a nudge", "a little more", "a bit more", "marginally"]
