# gyrod_daemon: (issue 7)
