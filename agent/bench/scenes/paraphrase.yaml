# The paraphrase suite's turns (issue L §3): nav episode id -> the same request as people say it.
# Written by hand, one line at a time; how: paraphrase.md beside this file. `template` is the nav
# suite's turn each paraphrase was written for (loading fails if the nav suite's turn changes).
paraphrases:
  - {id: nav-office-easy-00, voice: hurried,
     template: "move to the window in the meeting room",
     turns: ["meeting room window. go."]}
  - {id: nav-office-easy-01, voice: elderly,
     template: "drive to the gray door",
     turns: ["Would you be so kind as to drive over to the grey door, please?"]}
  - {id: nav-office-easy-02, voice: nonnative,
     template: "please go to the brown box",
     turns: ["please you go at the brown box"]}
  - {id: nav-office-easy-03, voice: child,
     template: "head over to the brown box",
     turns: ["robot!! go to the brown cardboard box!!"]}
  - {id: nav-office-easy-04, voice: roboticist,
     template: "take me to the fridge",
     turns: ["Plan a path to the refrigerator and stop at it."]}
  - {id: nav-office-easy-05, voice: casual,
     template: "take me to the white door in the hallway",
     turns: ["hey, um, can you head over to teh white door out in the hallway"]}
  - {id: nav-office-easy-06, voice: hurried,
     template: "move to the white door in the hallway",
     turns: ["white door, hallway. quick"]}
  - {id: nav-office-easy-07, voice: elderly,
     template: "navigate to the white door in the hallway",
     turns: ["I wonder if you could take yourself over to the white door in the hall, dear."]}
  - {id: nav-office-easy-08, voice: nonnative,
     template: "drive to the door in the lounge",
     turns: ["go until the door of the lounge"]}
  - {id: nav-office-easy-09, voice: child,
     template: "head over to the red sofa",
     turns: ["robot go sit by the red couch!!"]}
  - {id: nav-office-easy-10, voice: roboticist,
     template: "please go to the brown box",
     turns: ["Goal: the brown cardboard box. Execute."]}
  - {id: nav-office-easy-11, voice: casual,
     template: "drive to the whiteboard",
     turns: ["so, uh, the whiteboard? can you go there"]}
  - {id: nav-office-easy-12, voice: hurried,
     template: "drive to the blue sofa",
     turns: ["robot, blue couch, now"]}
  - {id: nav-office-easy-13, voice: elderly,
     template: "head over to the door in the lounge",
     turns: ["Could you please make your way to the door in the lounge, if it's no trouble?"]}
  - {id: nav-office-easy-14, voice: nonnative,
     template: "move to the red chair in the meeting room",
     turns: ["you go to red chair in meeting room, please"]}
  - {id: nav-office-easy-15, voice: child,
     template: "can you go to the window in the meeting room",
     turns: ["robot can u go to the meeting room window?? pleeease"]}
  - {id: nav-office-easy-16, voice: roboticist,
     template: "can you go to the plant in the lounge",
     turns: ["Navigate to the plant located in the lounge."]}
  - {id: nav-office-easy-17, voice: casual,
     template: "drive to the red chair in the conference room",
     turns: ["ok so drive over to the red chair in the confrence room, thx"]}
  - {id: nav-office-easy-18, voice: hurried,
     template: "take me to the red box",
     turns: ["red box on the white table!"]}
  - {id: nav-office-easy-19, voice: elderly,
     template: "please go to the door in the lounge",
     turns: ["I'd like you over by the door in the lounge, please."]}
  - {id: nav-office-medium-00, voice: nonnative,
     template: "navigate to the plant in the office a",
     turns: ["go to plant which is in office A"]}
  - {id: nav-office-medium-01, voice: child,
     template: "take me to the red chair in the conference room",
     turns: ["robot!! can we go to the red chair in the conference room?"]}
  - {id: nav-office-medium-02, voice: roboticist,
     template: "move to the door in the lounge",
     turns: ["Set a navigation goal at the lounge door."]}
  - {id: nav-office-medium-03, voice: casual,
     template: "go to the whiteboard",
     turns: ["hey buddy, go to the whitebaord real quick"]}
  - {id: nav-office-medium-04, voice: hurried,
     template: "navigate to the monitor",
     turns: ["the screen on the wooden desk, quick"]}
  - {id: nav-office-medium-05, voice: elderly,
     template: "navigate to the plant in the hallway",
     turns: ["Would you mind going over to the plant out in the corridor, please?"]}
  - {id: nav-office-medium-06, voice: nonnative,
     template: "move to the window in the meeting room",
     turns: ["I want you go to window in the meeting room"]}
  - {id: nav-office-medium-07, voice: child,
     template: "go to the wooden shelf in the storage room",
     turns: ["go to the wooden shelf in the storage room robot!! yay!"]}
  - {id: nav-office-medium-08, voice: roboticist,
     template: "head over to the plant in the meeting room",
     turns: ["Proceed to the plant in the meeting room."]}
  - {id: nav-office-medium-09, voice: casual,
     template: "move to the orange box",
     turns: ["umm go over to the orange box i guess"]}
  - {id: nav-office-medium-10, voice: hurried,
     template: "head over to the wooden desk",
     turns: ["wooden desk, go"]}
  - {id: nav-office-medium-11, voice: elderly,
     template: "move to the chair in the office a",
     turns: ["Would you please go and wait next to the chair in office A?"]}
  - {id: nav-office-medium-12, voice: nonnative,
     template: "go to the green box",
     turns: ["please go near of the green box"]}
  - {id: nav-office-medium-13, voice: child,
     template: "go to the window in the office b",
     turns: ["robot robot go to the window in office B!!"]}
  - {id: nav-office-medium-14, voice: roboticist,
     template: "go to the red chair in the meeting room",
     turns: ["Navigate to the red chair, meeting room."]}
  - {id: nav-office-medium-15, voice: casual,
     template: "drive to the cabinet",
     turns: ["could you, like, go over to the cabinet"]}
  - {id: nav-office-medium-16, voice: hurried,
     template: "go to the wooden shelf in the storage room",
     turns: ["storage room, wooden shelf. go"]}
  - {id: nav-office-medium-17, voice: elderly,
     template: "move to the blue sofa",
     turns: ["Would you be so good as to go over by the blue settee?"]}
  - {id: nav-office-medium-18, voice: nonnative,
     template: "go to the door in the meeting room",
     turns: ["go at door of meeting room"]}
  - {id: nav-office-medium-19, voice: child,
     template: "head over to the laptop",
     turns: ["robot can you go see the laptop on the white table!!"]}
  - {id: nav-office-hard-00, voice: roboticist,
     template: "go to the red chair in the meeting room, then the gray door",
     turns: ["Waypoint one: the red chair in the meeting room. Waypoint two: the grey door."]}
  - {id: nav-office-hard-01, voice: casual,
     template: "go to the chair in the office a and then to the counter",
     turns: ["hey so go to the chair in office a and then um the counter"]}
  - {id: nav-office-hard-02, voice: hurried,
     template: "go to the fridge and then to the laptop",
     turns: ["fridge, then laptop"]}
  - {id: nav-office-hard-03, voice: elderly,
     template: "first go to the window in the conference room, then go to the window in the office b",
     turns: ["Would you kindly go to the window in the conference room first, and after that to the window in office B?"]}
  - {id: nav-office-hard-04, voice: nonnative,
     template: "go to the laptop, then the brown box, then the orange box",
     turns: ["go to laptop, after to brown box, after to orange box"]}
  - {id: nav-office-hard-05, voice: child,
     template: "first go to the black chair in the conference room, then go to the monitor",
     turns: ["go to the black chair in the conference room and then the monitor!!"]}
  - {id: nav-office-hard-06, voice: roboticist,
     template: "first go to the shelf in the office a, then go to the white desk",
     turns: ["Navigate to the shelf in office A first, then to the white desk."]}
  - {id: nav-office-hard-07, voice: casual,
     template: "go to the wooden desk, then the white desk, then the blue chair",
     turns: ["ok go to the wooden desk, then teh white desk, and then the blue chair"]}
  - {id: nav-office-hard-08, voice: hurried,
     template: "go to the window in the meeting room and then to the chair in the office a",
     turns: ["meeting room window, then the chair in office A"]}
  - {id: nav-office-hard-09, voice: elderly,
     template: "go to the green chair in the meeting room, then the white table, then the gray shelf",
     turns: ["Could you please visit the green chair in the meeting room, then the white table, and then the grey shelf?"]}
  - {id: nav-office-hard-10, voice: nonnative,
     template: "go to the door in the meeting room and then to the window in the office a",
     turns: ["go to the door of meeting room and after that window of office A"]}
  - {id: nav-office-hard-11, voice: child,
     template: "go to the green chair in the meeting room, then the green box",
     turns: ["first the green chair in the meeting room and then the green box!! yay"]}
  - {id: nav-office-hard-12, voice: roboticist,
     template: "go to the gray shelf, then the green box, then the window in the office b",
     turns: ["Navigate to the grey metal shelf, then the green box, then the window in office B."]}
  - {id: nav-office-hard-13, voice: casual,
     template: "go to the plant in the meeting room, then the laptop, then the white door in the hallway",
     turns: ["uh go to the plant in the meeting room, then the laptop, then, um, the white door in the hallway"]}
  - {id: nav-office-hard-14, voice: hurried,
     template: "go to the shelf in the office a, then the blue chair, then the whiteboard",
     turns: ["shelf in office A, blue chair, whiteboard. go"]}
  - {id: nav-office-hard-15, voice: elderly,
     template: "first go to the gray door, then go to the whiteboard",
     turns: ["Would you go to the grey door first, please, and then over to the whiteboard?"]}
  - {id: nav-office-hard-16, voice: nonnative,
     template: "go to the fridge and then to the orange box",
     turns: ["go to the fridge and after go to orange box"]}
  - {id: nav-office-hard-17, voice: child,
     template: "go to the green box, then the cart, then the door in the lounge",
     turns: ["robot!! the green box first, then the cart, and then the door in the lounge!!"]}
  - {id: nav-office-hard-18, voice: roboticist,
     template: "first go to the window in the conference room, then go to the whiteboard",
     turns: ["Goal sequence: the conference room window, then the whiteboard."]}
  - {id: nav-office-hard-19, voice: casual,
     template: "go to the plant in the lounge and then to the green chair in the meeting room",
     turns: ["hey go to the plant in the lounge and after that the green chiar in the meeting room"]}
  - {id: nav-apartment-easy-00, voice: hurried,
     template: "take me to the bathtub",
     turns: ["the tub, now"]}
  - {id: nav-apartment-easy-01, voice: elderly,
     template: "head over to the wooden door in the hallway",
     turns: ["Would you be good enough to go over to the wooden door in the hallway, please?"]}
  - {id: nav-apartment-easy-02, voice: nonnative,
     template: "can you go to the wooden door in the hallway",
     turns: ["can you going to the door of wood in the hallway"]}
  - {id: nav-apartment-easy-03, voice: child,
     template: "go to the wooden door in the hallway",
     turns: ["robot!! go to the wooden door in the hall!!"]}
  - {id: nav-apartment-easy-04, voice: roboticist,
     template: "can you go to the wardrobe",
     turns: ["Navigate to the wardrobe and stop facing it."]}
  - {id: nav-apartment-easy-05, voice: casual,
     template: "move to the fridge",
     turns: ["hey can you, uh, go over to the fridge"]}
  - {id: nav-apartment-easy-06, voice: hurried,
     template: "please go to the wooden door in the hallway",
     turns: ["hallway, wooden door"]}
  - {id: nav-apartment-easy-07, voice: elderly,
     template: "head over to the brown chair",
     turns: ["Would you mind going to stand next to the brown chair, please?"]}
  - {id: nav-apartment-easy-08, voice: nonnative,
     template: "take me to the cabinet",
     turns: ["please to go to the black cabinet"]}
  - {id: nav-apartment-easy-09, voice: child,
     template: "go to the tv",
     turns: ["go to the telly robot!!"]}
  - {id: nav-apartment-easy-10, voice: roboticist,
     template: "drive to the bed",
     turns: ["Set the goal to the bed and execute."]}
  - {id: nav-apartment-easy-11, voice: casual,
     template: "drive to the bed",
     turns: ["um, could you go over by the bed"]}
  - {id: nav-apartment-easy-12, voice: hurried,
     template: "go to the toilet",
     turns: ["robot, the loo, quick"]}
  - {id: nav-apartment-easy-13, voice: elderly,
     template: "please go to the sink in the kitchen",
     turns: ["Would you be so kind as to go over to the kitchen sink?"]}
  - {id: nav-apartment-easy-14, voice: nonnative,
     template: "drive to the red chair",
     turns: ["go to the chair red"]}
  - {id: nav-apartment-easy-15, voice: child,
     template: "can you go to the bathtub",
     turns: ["can you go to the bathtub robot?? pretty please"]}
  - {id: nav-apartment-easy-16, voice: roboticist,
     template: "move to the table in the kitchen",
     turns: ["Navigate to the kitchen table."]}
  - {id: nav-apartment-easy-17, voice: casual,
     template: "drive to the white door in the hallway",
     turns: ["go to the brown- no wait, the white door in the hallway"]}
  - {id: nav-apartment-easy-18, voice: hurried,
     template: "navigate to the red chair",
     turns: ["red chair, go"]}
  - {id: nav-apartment-easy-19, voice: elderly,
     template: "please go to the wardrobe",
     turns: ["Could I ask you to go over to the wardrobe, please?"]}
  - {id: nav-apartment-medium-00, voice: nonnative,
     template: "head over to the table in the living room",
     turns: ["go to table that is in living room"]}
  - {id: nav-apartment-medium-01, voice: child,
     template: "take me to the window in the kitchen",
     turns: ["robot let's go to the kitchen window!!"]}
  - {id: nav-apartment-medium-02, voice: roboticist,
     template: "drive to the door in the kitchen",
     turns: ["Navigate to the kitchen door."]}
  - {id: nav-apartment-medium-03, voice: casual,
     template: "move to the white lamp",
     turns: ["um go to the white lamp pls"]}
  - {id: nav-apartment-medium-04, voice: hurried,
     template: "drive to the blue chair",
     turns: ["blue chair. now."]}
  - {id: nav-apartment-medium-05, voice: elderly,
     template: "move to the toilet",
     turns: ["Would you mind making your way to the lavatory, please?"]}
  - {id: nav-apartment-medium-06, voice: nonnative,
     template: "take me to the white lamp",
     turns: ["I want go to the white lamp"]}
  - {id: nav-apartment-medium-07, voice: child,
     template: "navigate to the white door in the hallway",
     turns: ["robot!!! the white door in the hallway!!"]}
  - {id: nav-apartment-medium-08, voice: roboticist,
     template: "move to the book",
     turns: ["Target: the blue book on the wooden table. Navigate there."]}
  - {id: nav-apartment-medium-09, voice: casual,
     template: "can you go to the white door in the hallway",
     turns: ["hey so can u go to the white door in the hallway"]}
  - {id: nav-apartment-medium-10, voice: hurried,
     template: "please go to the shelf",
     turns: ["the shelf. go."]}
  - {id: nav-apartment-medium-11, voice: elderly,
     template: "move to the white door in the hallway",
     turns: ["Would you please go and wait by the white door in the hallway?"]}
  - {id: nav-apartment-medium-12, voice: nonnative,
     template: "navigate to the plant in the bedroom",
     turns: ["go to the plant in bedroom, please"]}
  - {id: nav-apartment-medium-13, voice: child,
     template: "please go to the yellow box",
     turns: ["go to the yellow box robot!! the yellow one!!"]}
  - {id: nav-apartment-medium-14, voice: roboticist,
     template: "please go to the fridge",
     turns: ["Navigate to the refrigerator."]}
  - {id: nav-apartment-medium-15, voice: casual,
     template: "move to the cup",
     turns: ["um could you go over to the mug on the kitchen table"]}
  - {id: nav-apartment-medium-16, voice: hurried,
     template: "move to the tv",
     turns: ["TV. go."]}
  - {id: nav-apartment-medium-17, voice: elderly,
     template: "drive to the brown chair",
     turns: ["I'd like you over by the brown chair, please."]}
  - {id: nav-apartment-medium-18, voice: nonnative,
     template: "move to the shelf",
     turns: ["you go to shelf, please"]}
  - {id: nav-apartment-medium-19, voice: child,
     template: "move to the table in the kitchen",
     turns: ["robot go to the kitchen table!! yay"]}
  - {id: nav-apartment-hard-00, voice: roboticist,
     template: "go to the sink in the kitchen and then to the yellow lamp",
     turns: ["Navigate to the kitchen sink, then to the yellow lamp."]}
  - {id: nav-apartment-hard-01, voice: casual,
     template: "go to the plant in the living room, then the counter, then the window in the kitchen",
     turns: ["ok so go to the plant in the living room, then the counter, and then, uh, the kitchen window"]}
  - {id: nav-apartment-hard-02, voice: hurried,
     template: "go to the cabinet and then to the white chair",
     turns: ["cabinet, then white chair"]}
  - {id: nav-apartment-hard-03, voice: elderly,
     template: "first go to the red chair, then go to the fridge",
     turns: ["Would you go to the red chair first, and then over to the refrigerator, please?"]}
  - {id: nav-apartment-hard-04, voice: nonnative,
     template: "first go to the red chair, then go to the white lamp",
     turns: ["first you go red chair, after white lamp"]}
  - {id: nav-apartment-hard-05, voice: child,
     template: "go to the door in the kitchen and then to the plant in the bedroom",
     turns: ["go to the kitchen door and then the plant in the bedroom!!"]}
  - {id: nav-apartment-hard-06, voice: roboticist,
     template: "go to the red box, then the cabinet, then the yellow box",
     turns: ["Waypoints: the red box, the cabinet, the yellow box, in that order."]}
  - {id: nav-apartment-hard-07, voice: casual,
     template: "go to the counter, then the table in the living room",
     turns: ["um go to the counter, then the table in the living room"]}
  - {id: nav-apartment-hard-08, voice: hurried,
     template: "first go to the yellow lamp, then go to the bed",
     turns: ["yellow lamp, then bed"]}
  - {id: nav-apartment-hard-09, voice: elderly,
     template: "go to the bed, then the brown chair, then the red box",
     turns: ["Could you please go to the bed, then to the brown chair, and then to the red box?"]}
  - {id: nav-apartment-hard-10, voice: nonnative,
     template: "go to the red box, then the door in the kitchen",
     turns: ["go to red box and after to door of kitchen"]}
  - {id: nav-apartment-hard-11, voice: child,
     template: "go to the red box, then the plant in the living room",
     turns: ["go to the red box and then the plant in the living room!!!"]}
  - {id: nav-apartment-hard-12, voice: roboticist,
     template: "go to the fridge, then the yellow lamp, then the trash_can",
     turns: ["Navigate to the refrigerator, then the yellow lamp, then the waste bin."]}
  - {id: nav-apartment-hard-13, voice: casual,
     template: "first go to the white chair, then go to the book",
     turns: ["hey go to the white chair and then teh book"]}
  - {id: nav-apartment-hard-14, voice: hurried,
     template: "first go to the tv, then go to the red chair",
     turns: ["telly, then red chair"]}
  - {id: nav-apartment-hard-15, voice: elderly,
     template: "go to the yellow box, then the plant in the bedroom, then the shelf",
     turns: ["Would you be so kind as to go to the yellow box, then the plant in the bedroom, and lastly the shelf?"]}
  - {id: nav-apartment-hard-16, voice: nonnative,
     template: "first go to the yellow lamp, then go to the table in the living room",
     turns: ["go yellow lamp first, then table of living room"]}
  - {id: nav-apartment-hard-17, voice: child,
     template: "first go to the table in the living room, then go to the yellow box",
     turns: ["go to the table in the living room and then the yellow box robot!!"]}
  - {id: nav-apartment-hard-18, voice: roboticist,
     template: "go to the sink in the kitchen, then the plant in the living room, then the window in the bathroom",
     turns: ["Navigate to the kitchen sink, then the plant in the living room, then the bathroom window."]}
  - {id: nav-apartment-hard-19, voice: casual,
     template: "go to the sink in the bathroom, then the book, then the shelf",
     turns: ["uh go to the bathroom sink, then the book, then the shelf"]}
  - {id: nav-lab-easy-00, voice: hurried,
     template: "please go to the gray door",
     turns: ["grey door. go"]}
  - {id: nav-lab-easy-01, voice: elderly,
     template: "please go to the blue stool",
     turns: ["Would you kindly go and stand by the blue stool, please?"]}
  - {id: nav-lab-easy-02, voice: nonnative,
     template: "navigate to the black stool",
     turns: ["you can go to the black stool?"]}
  - {id: nav-lab-easy-03, voice: child,
     template: "navigate to the shelf",
     turns: ["robot go to the shelf in the storeroom!!"]}
  - {id: nav-lab-easy-04, voice: roboticist,
     template: "please go to the shelf",
     turns: ["Navigate to the metal shelving unit."]}
  - {id: nav-lab-easy-05, voice: casual,
     template: "head over to the orange box",
     turns: ["hey uh head to the orange box on the cart"]}
  - {id: nav-lab-easy-06, voice: hurried,
     template: "move to the green stool",
     turns: ["green stool!"]}
  - {id: nav-lab-easy-07, voice: elderly,
     template: "can you go to the gray door",
     turns: ["Could you possibly make your way over to the grey door, please?"]}
  - {id: nav-lab-easy-08, voice: nonnative,
     template: "drive to the blue box",
     turns: ["go until blue box"]}
  - {id: nav-lab-easy-09, voice: child,
     template: "navigate to the gray cart",
     turns: ["robot go to the grey trolley!!"]}
  - {id: nav-lab-easy-10, voice: roboticist,
     template: "head over to the blue cart",
     turns: ["Navigate to the blue cart and hold position."]}
  - {id: nav-lab-easy-11, voice: casual,
     template: "move to the purple box",
     turns: ["um, go to the purpel box on the white bench"]}
  - {id: nav-lab-easy-12, voice: hurried,
     template: "head over to the plant in the office nook",
     turns: ["office nook plant"]}
  - {id: nav-lab-easy-13, voice: elderly,
     template: "take me to the red stool",
     turns: ["I'd like you over by the red stool, if you please."]}
  - {id: nav-lab-easy-14, voice: nonnative,
     template: "move to the gray door",
     turns: ["please go to the door gray"]}
  - {id: nav-lab-easy-15, voice: child,
     template: "head over to the gray bench",
     turns: ["go to the grey bench robot!!! wheee"]}
  - {id: nav-lab-easy-16, voice: roboticist,
     template: "go to the sink",
     turns: ["Navigate to the lab sink."]}
  - {id: nav-lab-easy-17, voice: casual,
     template: "go to the chair",
     turns: ["hey could you go over by the chair"]}
  - {id: nav-lab-easy-18, voice: hurried,
     template: "go to the yellow stool",
     turns: ["robot, yellow stool"]}
  - {id: nav-lab-easy-19, voice: elderly,
     template: "drive to the laptop",
     turns: ["Would you mind going over to the laptop computer, please?"]}
  - {id: nav-lab-medium-00, voice: nonnative,
     template: "navigate to the window in the storeroom",
     turns: ["go to window of the storeroom"]}
  - {id: nav-lab-medium-01, voice: child,
     template: "move to the sink",
     turns: ["go to the sink robot!!! yay"]}
  - {id: nav-lab-medium-02, voice: roboticist,
     template: "navigate to the wooden bench",
     turns: ["Navigate to the wooden workbench."]}
  - {id: nav-lab-medium-03, voice: casual,
     template: "drive to the monitor",
     turns: ["so um drive over to the monitor on the white bench"]}
  - {id: nav-lab-medium-04, voice: hurried,
     template: "take me to the desk",
     turns: ["desk. go."]}
  - {id: nav-lab-medium-05, voice: elderly,
     template: "take me to the red box in the lab",
     turns: ["Would you please go over to the red box in the lab?"]}
  - {id: nav-lab-medium-06, voice: nonnative,
     template: "drive to the desk",
     turns: ["go at desk please"]}
  - {id: nav-lab-medium-07, voice: child,
     template: "can you go to the green stool",
     turns: ["robot!!! go to the green stool!!"]}
  - {id: nav-lab-medium-08, voice: roboticist,
     template: "drive to the purple box",
     turns: ["Navigate to the purple box."]}
  - {id: nav-lab-medium-09, voice: casual,
     template: "drive to the laptop",
     turns: ["hey buddy go over to the laptop on the wooden bench"]}
  - {id: nav-lab-medium-10, voice: hurried,
     template: "head over to the orange box",
     turns: ["orange box. fast"]}
  - {id: nav-lab-medium-11, voice: elderly,
     template: "please go to the laptop",
     turns: ["Could you kindly take yourself over to the laptop?"]}
  - {id: nav-lab-medium-12, voice: nonnative,
     template: "can you go to the blue box",
     turns: ["you can go to the blue box?"]}
  - {id: nav-lab-medium-13, voice: child,
     template: "can you go to the green box",
     turns: ["robot go to the green box!!! go robot!!"]}
  - {id: nav-lab-medium-14, voice: roboticist,
     template: "move to the desk",
     turns: ["Set the desk as the navigation goal."]}
  - {id: nav-lab-medium-15, voice: casual,
     template: "take me to the shelf",
     turns: ["um, can you go to the shelf? thx"]}
  - {id: nav-lab-medium-16, voice: hurried,
     template: "navigate to the black stool",
     turns: ["black stool. go"]}
  - {id: nav-lab-medium-17, voice: elderly,
     template: "take me to the monitor",
     turns: ["Would you be so kind as to go to the computer monitor, please?"]}
  - {id: nav-lab-medium-18, voice: nonnative,
     template: "take me to the plant in the office nook",
     turns: ["go to plant in the office nook please"]}
  - {id: nav-lab-medium-19, voice: child,
     template: "navigate to the brown box",
     turns: ["go to the brown box robot!! the cardboard one!!"]}
  - {id: nav-lab-hard-00, voice: roboticist,
     template: "go to the blue cart and then to the green box",
     turns: ["Navigate to the blue cart, then the green box."]}
  - {id: nav-lab-hard-01, voice: casual,
     template: "go to the desk, then the chair",
     turns: ["hey go to the desk and then, um, the chair"]}
  - {id: nav-lab-hard-02, voice: hurried,
     template: "go to the gray bench, then the red stool",
     turns: ["grey bench, then red stool"]}
  - {id: nav-lab-hard-03, voice: elderly,
     template: "go to the red box in the storeroom, then the purple box, then the plant in the lab",
     turns: ["Would you please go to the red box in the storeroom, then the purple box, and then the plant in the lab?"]}
  - {id: nav-lab-hard-04, voice: nonnative,
     template: "go to the cabinet and then to the blue cart",
     turns: ["go to cabinet and after to blue cart"]}
  - {id: nav-lab-hard-05, voice: child,
     template: "go to the red stool, then the gray bench, then the chair",
     turns: ["go to the red stool and the grey bench and then the chair!!"]}
  - {id: nav-lab-hard-06, voice: roboticist,
     template: "go to the red box in the lab, then the wooden bench, then the gray cart",
     turns: ["Navigate to the red box in the lab, then the wooden bench, then the grey metal cart."]}
  - {id: nav-lab-hard-07, voice: casual,
     template: "first go to the green stool, then go to the gray cart",
     turns: ["ok first the green stool, then teh gray cart"]}
  - {id: nav-lab-hard-08, voice: hurried,
     template: "first go to the plant in the lab, then go to the wooden bench",
     turns: ["lab plant, then wooden bench"]}
  - {id: nav-lab-hard-09, voice: elderly,
     template: "go to the purple box, then the blue box, then the red stool",
     turns: ["Could you go to the purple box, then the blue box, and after that the red stool, please?"]}
  - {id: nav-lab-hard-10, voice: nonnative,
     template: "go to the gray door and then to the gray bench",
     turns: ["go to the gray door, after go to the gray bench"]}
  - {id: nav-lab-hard-11, voice: child,
     template: "go to the sink and then to the brown box",
     turns: ["go to the sink and then the brown box robot!!!"]}
  - {id: nav-lab-hard-12, voice: roboticist,
     template: "go to the gray cart and then to the monitor",
     turns: ["Navigate to the grey cart, then to the monitor."]}
  - {id: nav-lab-hard-13, voice: casual,
     template: "first go to the window in the storeroom, then go to the gray bench",
     turns: ["um go to the window in the storeroom and then the, uh, gray bench"]}
  - {id: nav-lab-hard-14, voice: hurried,
     template: "go to the gray cart, then the yellow stool, then the blue stool",
     turns: ["grey cart, yellow stool, blue stool"]}
  - {id: nav-lab-hard-15, voice: elderly,
     template: "go to the window in the storeroom, then the sink",
     turns: ["Would you mind going to the window in the storeroom, and then to the sink?"]}
  - {id: nav-lab-hard-16, voice: nonnative,
     template: "go to the gray door, then the orange box, then the chair",
     turns: ["go to gray door, then orange box, after the chair"]}
  - {id: nav-lab-hard-17, voice: child,
     template: "go to the wooden bench, then the wooden door, then the brown box",
     turns: ["robot go to the wooden bench!! and then the wooden door!! and then the brown box!!"]}
  - {id: nav-lab-hard-18, voice: roboticist,
     template: "first go to the red box in the lab, then go to the gray cart",
     turns: ["Navigate to the red box in the lab first, then the grey cart."]}
  - {id: nav-lab-hard-19, voice: casual,
     template: "go to the window in the storeroom, then the red box in the storeroom",
     turns: ["hey go to the storeroom window and then the red box in the storeroom too"]}
  - {id: unseen-gen101-easy-00, voice: hurried,
     template: "head over to the cabinet in the kitchen 2",
     turns: ["kitchen 2, the cabinet"]}
  - {id: unseen-gen101-easy-01, voice: elderly,
     template: "please go to the window in the kitchen 1",
     turns: ["Would you please go over to the window in kitchen 1?"]}
  - {id: unseen-gen101-easy-02, voice: nonnative,
     template: "drive to the book in the office 1",
     turns: ["please go until the book on the white desk"]}
  - {id: unseen-gen101-medium-00, voice: child,
     template: "can you go to the purple table",
     turns: ["robot!! go to the purple table!!"]}
  - {id: unseen-gen101-medium-01, voice: roboticist,
     template: "navigate to the book in the office 1",
     turns: ["Navigate to the book on the white desk in office 1."]}
  - {id: unseen-gen101-medium-02, voice: casual,
     template: "drive to the gray box in the storage room 1",
     turns: ["um can you drive over to the grey box in storage room 1"]}
  - {id: unseen-gen101-hard-00, voice: hurried,
     template: "go to the gray cup and then to the book in the office 1",
     turns: ["grey cup on the blue shelf, then the book in office 1"]}
  - {id: unseen-gen101-hard-01, voice: elderly,
     template: "go to the black cabinet, then the pink cup, then the plant in the kitchen 1",
     turns: ["Would you be so kind as to go to the black cabinet, then the pink cup, and then the plant in kitchen 1?"]}
  - {id: unseen-gen101-hard-02, voice: nonnative,
     template: "go to the sofa, then the desk",
     turns: ["go to the couch and after the desk"]}
  - {id: unseen-gen102-easy-00, voice: child,
     template: "go to the green shelf",
     turns: ["robot go to the green shelf!!"]}
  - {id: unseen-gen102-easy-01, voice: roboticist,
     template: "please go to the green cabinet",
     turns: ["Navigate to the green cabinet."]}
  - {id: unseen-gen102-easy-02, voice: casual,
     template: "move to the plant in the office 2",
     turns: ["hey, uh, go over to the plant in office 2"]}
  - {id: unseen-gen102-medium-00, voice: hurried,
     template: "take me to the gray box",
     turns: ["grey box. go"]}
  - {id: unseen-gen102-medium-01, voice: elderly,
     template: "move to the window in the office 1",
     turns: ["Could you please go and wait by the window in office 1?"]}
  - {id: unseen-gen102-medium-02, voice: nonnative,
     template: "please go to the blue chair in the office 2",
     turns: ["go to blue chair of office 2"]}
  - {id: unseen-gen102-hard-00, voice: child,
     template: "go to the blue shelf and then to the orange box",
     turns: ["go to the blue shelf and then the orange box!!"]}
  - {id: unseen-gen102-hard-01, voice: roboticist,
     template: "go to the pink box, then the blue shelf, then the orange desk",
     turns: ["Navigate to the pink box on the purple desk, then the blue shelf, then the orange desk."]}
  - {id: unseen-gen102-hard-02, voice: casual,
     template: "go to the bed, then the blue chair in the office 1",
     turns: ["um go to the bed and then the blue chair in office 1"]}
  - {id: unseen-gen103-easy-00, voice: hurried,
     template: "navigate to the pink chair",
     turns: ["robot, pink chair"]}
  - {id: unseen-gen103-easy-01, voice: elderly,
     template: "drive to the green shelf",
     turns: ["I'd like you over by the green shelf, please."]}
  - {id: unseen-gen103-easy-02, voice: nonnative,
     template: "go to the black box",
     turns: ["go near to the black box"]}
  - {id: unseen-gen103-medium-00, voice: child,
     template: "navigate to the door in the kitchen 1",
     turns: ["robot go to the door in kitchen 1!!"]}
  - {id: unseen-gen103-medium-01, voice: roboticist,
     template: "go to the purple box",
     turns: ["Proceed to the purple box."]}
  - {id: unseen-gen103-medium-02, voice: casual,
     template: "take me to the window in the office 1",
     turns: ["hey so can u take me to teh window in office 1"]}
  - {id: unseen-gen103-hard-00, voice: hurried,
     template: "go to the blue chair and then to the desk",
     turns: ["blue chair, then desk"]}
  - {id: unseen-gen103-hard-01, voice: elderly,
     template: "go to the sofa, then the brown shelf, then the gray chair",
     turns: ["Would you go to the sofa first, then the brown shelf, and then the grey chair, please?"]}
  - {id: unseen-gen103-hard-02, voice: nonnative,
     template: "go to the red chair, then the gray book",
     turns: ["go to red chair and after to gray book on the table"]}
