"""What every test of the suite shares."""

import signal

# A shell starts a background job (`make test &`, nohup, some CI runners) with SIGINT
# ignored, and every process inherits that through exec: the nodes and `rot` commands that
# the tests interrupt with SIGINT, as Ctrl-C would, then never see it. A handler here makes
# the processes the tests start take SIGINT again.
signal.signal(signal.SIGINT, signal.default_int_handler)
