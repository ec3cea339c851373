# not run by io: only its existence is checked
