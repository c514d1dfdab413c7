"""nacbot-vision: a small RGB-D instance segmenter with attribute heads, trained on rendered training scenes.

Training side only (dataset rendering uses the simulator as a library); the run-time backend
(vlmnode.backends.learned) needs only torch and the weights.
"""
