"""The compile server: a warm process that runs ``cgpy compile`` for short-lived clients.

``key`` names a server (the installation and the settings a compile depends on) and its folder,
``client`` is what ``cgpy compile`` runs first (it imports almost nothing), ``daemon`` is the
server's loop and its workers, ``freshness`` tells whether the server's code is still the
code on disk.  ``cgpy server start|stop|status`` is ``cli/server.py``.
"""
