"""The Basket-Ball bounds: the hand-written catcher, through Kuka's shipped output modules, keeps every ball."""
from unn_rl.basket_ball_bounds import bounds


def test_the_catcher_keeps_every_ball_where_doing_nothing_drops_most():
    figures = bounds("kuka", episodes=4)
    assert set(figures) == {"doing nothing", "hand-written catcher"}
    assert figures["hand-written catcher"] == {"kept": 2000.0, "caught": 1.0}  # the whole 2,000-step test episode
    assert figures["doing nothing"]["kept"] < 1000 and figures["doing nothing"]["caught"] < 1.0
