add_subdirectory(bash-completion)
