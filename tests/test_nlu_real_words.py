"""The typo fixer keeps real English words (the encoder's vocabulary) and still fixes real typos."""
from agent.llm.nlu.decode import spelled
from agent.llm.nlu.real_words import encoder_words, is_real_word


def test_encoder_vocabulary_gives_thousands_of_real_words() -> None:
    words = encoder_words()
    assert len(words) > 10_000
    assert "kitchen" in words and "kitchn" not in words


def test_real_words_are_never_respelt_into_vocabulary_names() -> None:
    # each of these was turned into a name before ('statue', 'walking', 'closet', 'rack')
    for w in ("status", "talking", "closest", "track", "freeze"):
        assert is_real_word(w)
        assert spelled(w) == w


def test_typos_are_still_fixed() -> None:
    assert spelled("kitchn") == "kitchen"
    assert spelled("tabel") == "table"
    assert spelled("coffe") == "coffee"


def test_short_words_stay_correctable() -> None:
    assert not is_real_word("lamb")  # four letters: may be a garbled 'lamp'
