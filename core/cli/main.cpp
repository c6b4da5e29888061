// Scaffolding: replaced by the CLI implementation.
int main() { return 1; }
