/* Flash probe baseline (tools/bench/35-routine-size.sh): the start-up and run time alone. */
int main(void);

int main(void)
{
    return 0;
}
