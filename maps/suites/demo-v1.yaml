# A small suite on the embedded demo area, so that the leaderboard runs without the shared maps.
name: demo-v1
version: 1
description: >
  The demo area's suite: its 24 authors'-format tasks in public, and the operator's hidden areas
  (--hidden-maps) with 8 secret random tasks each where they have no task file.
splits:
  - name: val
    description: The demo area's 24 tasks (public).
    areas: [demo]
    tasks: authors
    protocol: authors
  - name: test
    description: The hidden areas' authors' tasks, else 8 random tasks each from start rooms.
    hidden: true
    tasks: authors
    otherwise:
      random: {count: 8, starts: room}
    protocol: authors
