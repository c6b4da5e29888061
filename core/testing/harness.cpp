// Scaffolding: replaced by the harness implementation (executor work).
