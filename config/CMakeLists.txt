# gyrod_config: (issue 7)
