from colornav.cli import app

app(prog_name="colornav")
