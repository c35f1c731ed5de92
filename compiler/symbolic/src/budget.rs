//! A limit on the work of one build, and a cancellation hook, for callers that must stay
//! responsive (the language server builds models while the user types).
//!
//! [`limited`] runs a closure with a budget of operations on the current thread: every call of
//! a node constructor (a new node or a hash-consing hit) is one operation ([`charge`], called
//! where [`crate::Graph`] interns), and so is a step of the model generators' own recursive
//! work (the evaluation of a parameter's value). Going over the budget unwinds to [`limited`],
//! which returns [`OverBudget`]. In a [`polling`] scope, every [`POLL_EVERY`] operations the
//! caller's poll runs, and may unwind itself (the language server's poll unwinds with salsa's
//! cancellation when an edit is pending: that payload goes on to the caller).
//!
//! Without a scope (the command line), [`charge`] counts nothing and nothing is limited.

use std::cell::RefCell;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::rc::Rc;

/// How many operations run between two calls of the scope's poll.
pub const POLL_EVERY: u64 = 4096;

/// A build stopped because it went over its budget of operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverBudget {
    /// The budget it went over.
    pub limit: u64,
}

impl std::fmt::Display for OverBudget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "more than {} symbolic operations", self.limit)
    }
}

/// The scope of the current thread.
#[derive(Clone)]
struct Scope {
    limit: u64,
    used: u64,
    poll: Option<Rc<dyn Fn()>>,
}

thread_local! {
    static SCOPE: RefCell<Option<Scope>> = const { RefCell::new(None) };
}

/// Restores the enclosing scope when a scope ends, also by unwinding.
struct Restore(Option<Scope>);

impl Drop for Restore {
    fn drop(&mut self) {
        let outer = self.0.take();
        SCOPE.with(|s| *s.borrow_mut() = outer);
    }
}

fn enter(scope: Scope) -> Restore {
    Restore(SCOPE.with(|s| s.borrow_mut().replace(scope)))
}

/// Runs `f` calling `poll` every [`POLL_EVERY`] graph operations on this thread, without a
/// limit; `poll` may unwind (its payload goes on to the caller).
pub fn polling<T>(poll: Rc<dyn Fn()>, f: impl FnOnce() -> T) -> T {
    let _restore = enter(Scope { limit: u64::MAX, used: 0, poll: Some(poll) });
    f()
}

/// Runs `f` with at most `limit` graph operations on this thread (the enclosing scope's poll
/// still runs): over the limit, `f` stops and the result is [`OverBudget`].
pub fn limited<T>(limit: u64, f: impl FnOnce() -> T) -> Result<T, OverBudget> {
    let poll = SCOPE.with(|s| s.borrow().as_ref().and_then(|s| s.poll.clone()));
    let _restore = enter(Scope { limit, used: 0, poll });
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => Ok(v),
        Err(payload) => match payload.downcast::<OverBudget>() {
            Ok(over) => Err(*over),
            Err(other) => resume_unwind(other),
        },
    }
}

/// One operation (a graph constructor call, a step of a recursive evaluation): counted against the current scope's budget, if there is one. Over the
/// budget, unwinds to [`limited`]; every [`POLL_EVERY`] operations, runs the scope's poll.
#[inline]
pub fn charge() {
    let poll = SCOPE.with(|s| {
        let mut s = s.borrow_mut();
        let scope = s.as_mut()?;
        scope.used += 1;
        if scope.used > scope.limit {
            // not a panic (no hook runs): [`limited`] turns it into its error value
            resume_unwind(Box::new(OverBudget { limit: scope.limit }));
        }
        if scope.used % POLL_EVERY == 0 { scope.poll.clone() } else { None }
    });
    if let Some(poll) = poll {
        poll();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Graph, SymbolKind};

    /// `x_{k+1} = y·sin(x_k)`, `n` times: a few operations a step.
    fn chain(n: usize) -> usize {
        let mut g = Graph::new();
        let y = g.var("y", SymbolKind::GENERIC);
        let mut x = g.var("x", SymbolKind::GENERIC);
        for _ in 0..n {
            let s = g.sin(x);
            x = g.mul2(y, s);
        }
        g.len()
    }

    #[test]
    fn a_build_over_its_budget_is_an_error_value() {
        assert!(limited(1_000_000, || chain(10)).is_ok());
        assert_eq!(limited(100, || chain(1000)), Err(OverBudget { limit: 100 }));
        // the scope has ended: nothing is limited
        assert_eq!(chain(1000), chain(1000));
    }

    #[test]
    fn the_poll_runs_and_may_unwind() {
        struct Stop;
        let polled = std::rc::Rc::new(std::cell::Cell::new(0u64));
        let seen = polled.clone();
        polling(Rc::new(move || seen.set(seen.get() + 1)), || chain(5000));
        assert!(polled.get() >= 2, "polled {} times", polled.get());
        // a limited scope inside keeps polling
        let before = polled.get();
        let seen = polled.clone();
        let inner = polling(Rc::new(move || seen.set(seen.get() + 1)), || limited(1_000_000, || chain(5000)));
        assert!(inner.is_ok() && polled.get() > before);
        let unwound = catch_unwind(|| polling(Rc::new(|| resume_unwind(Box::new(Stop))), || chain(5000)));
        assert!(unwound.is_err_and(|p| p.is::<Stop>()));
        // the scope was restored while unwinding
        assert!(SCOPE.with(|s| s.borrow().is_none()));
    }

    #[test]
    fn an_inner_scope_replaces_the_outer_until_it_ends() {
        let outer = limited(50_000, || {
            let inner = limited(10, || chain(100));
            (inner, chain(10))
        });
        let (inner, _) = outer.expect("the outer budget holds");
        assert_eq!(inner, Err(OverBudget { limit: 10 }));
    }
}
