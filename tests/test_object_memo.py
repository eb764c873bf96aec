"""The solve layer's memos (magspring.solve._memo): BoundedMemo, by key, bounded, oldest out first; ObjectMemo, the weak
per-object memo on it, found by identity, never keeping an object alive nor mistaking another object for it."""

from __future__ import annotations

import gc
import threading

import pytest

from magspring.solve._memo import MISSING, BoundedMemo, ObjectMemo


class Thing:
    pass


class Slotted:
    __slots__ = ("x",)


def test_lookup_finds_what_was_stored_for_that_object_only():
    memo = ObjectMemo(4)
    a, b = Thing(), Thing()
    assert memo.lookup(a) is MISSING
    assert memo.store(a, None)  # a stored None is a value, not a miss
    assert memo.lookup(a) is None
    assert memo.lookup(b) is MISSING
    memo.store(b, "b")
    assert memo.lookup(b) == "b" and memo.lookup(a) is None


def test_an_entry_goes_with_its_object_and_a_dead_entry_is_never_a_hit():
    memo = ObjectMemo(4)
    a = Thing()
    memo.store(a, 1)
    key = id(a)
    del a
    gc.collect()
    assert key not in memo.entries
    # an entry whose object died but which is still there (as if the callback had not run yet) is a miss for a new
    # object that reuses the id
    c = Thing()
    dead = Thing()
    memo.store(dead, 2)
    ref, _ = memo.entries[id(dead)]
    memo.entries[id(c)] = (lambda: None, 3)  # a dead reference under c's id
    assert memo.lookup(c) is MISSING
    assert ref() is dead


def test_the_oldest_entries_go_first_and_the_size_is_kept():
    memo = ObjectMemo(2)
    xs = [Thing() for _ in range(3)]
    for i, x in enumerate(xs):
        memo.store(x, i)
    assert len(memo.entries) == 2
    assert memo.lookup(xs[0]) is MISSING and memo.lookup(xs[1]) == 1 and memo.lookup(xs[2]) == 2


def test_an_object_without_weak_references_is_not_stored():
    memo = ObjectMemo(2)
    s = Slotted()
    assert memo.store(s, 1) is False
    assert memo.lookup(s) is MISSING and not memo.entries


def test_threads_storing_at_once_keep_the_bound():
    memo = ObjectMemo(8)
    keep = [Thing() for _ in range(400)]

    def work(part):
        for x in part:
            memo.store(x, id(x))

    ts = [threading.Thread(target=work, args=(keep[i::4],)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert len(memo.entries) <= 8
    assert all(memo.lookup(x) in (MISSING, id(x)) for x in keep)


def test_a_memo_holds_at_least_one_entry():
    with pytest.raises(ValueError, match="at least one entry"):
        ObjectMemo(0)


@pytest.mark.parametrize("size", [0, -1, 2.0, True, "4"])
def test_a_bounded_memo_needs_a_positive_int_size(size):
    with pytest.raises(ValueError, match="size must be an int > 0"):
        BoundedMemo(size)


def test_a_bounded_memo_keeps_the_newest_entries_and_gets_them_by_key():
    memo = BoundedMemo(3)
    for i in range(5):
        memo.put(("k", i), i * 10)
    assert len(memo) == 3
    assert list(memo.entries) == [("k", 2), ("k", 3), ("k", 4)]  # the oldest went first
    assert memo.get(("k", 4)) == 40 and memo.get(("k", 0)) is None and memo.get(("k", 0), MISSING) is MISSING
    memo.put(("k", 3), "again")  # replacing an entry in a full memo still evicts the oldest first
    assert memo.get(("k", 3)) == "again" and len(memo) <= 3
    memo.clear()
    assert len(memo) == 0 and memo.get(("k", 4)) is None
    memo.put("after", 1)  # get is still the live dictionary's after clear()
    assert memo.get("after") == 1


def test_threads_putting_at_once_keep_the_bound_of_a_bounded_memo():
    memo = BoundedMemo(8)

    def work(lo):
        for k in range(lo, lo + 500):
            memo.put(k, -k)

    ts = [threading.Thread(target=work, args=(1000 * i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert len(memo) <= 8 and all(memo.get(k) == -k for k in memo.entries)
