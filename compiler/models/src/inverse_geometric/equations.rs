//! The equation types of table 2.1 (Paul's method) and table 2.2 (Pieper's method):
//! recognition in a set of equations and their closed-form solutions with every branch.
//! (Owned by the Paul helper; interface below.)
